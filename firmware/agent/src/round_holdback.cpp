#include "dfcov/agent/round_holdback.hpp"

namespace dfcov::agent {

namespace {
// Far below any round spacing (T/R ≥ 1 ms) and far above the rounding of t_k + r·T/R.
constexpr double kSameRound_s = 1e-6;
}  // namespace

bool RoundHoldback::due(double message_time_s, double round_time_s) {
  return message_time_s < round_time_s - kSameRound_s;
}

bool RoundHoldback::hold(const ctrl::ConnectivityMessage& message) {
  for (ctrl::ConnectivityMessage& h : held_) {
    if (h.source_id != message.source_id) continue;
    if (message.time_s > h.time_s) h = message;
    return false;
  }
  if (is_ok(held_.push_back(message))) return false;
  ctrl::ConnectivityMessage* stalest = held_.begin();
  for (ctrl::ConnectivityMessage& h : held_) stalest = h.time_s < stalest->time_s ? &h : stalest;
  *stalest = message;
  return true;
}

bool RoundHoldback::release(double round_time_s, ctrl::ConnectivityMessage& out) {
  for (std::size_t i = 0; i < held_.size(); ++i) {
    if (!due(held_[i].time_s, round_time_s)) continue;
    out = held_[i];
    held_[i] = held_[held_.size() - 1];
    held_.pop_back();
    return true;
  }
  return false;
}

}  // namespace dfcov::agent
