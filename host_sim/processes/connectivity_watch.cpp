#include "processes/connectivity_watch.hpp"

#include <cmath>

#include "dfcov/agent/connectivity_conversions.hpp"
#include "dfcov/agent/round_holdback.hpp"

namespace dfcov::sim {

void ConnectivityWatch::add_agent(std::uint16_t id, const ctrl::ConnectivityParams& params) {
  agents_[id] = Heard{};
  agents_[id].params = params;
}

void ConnectivityWatch::take(const dfcov_msg_ConnectivityState& state) {
  const auto it = agents_.find(state.source_id);
  if (it == agents_.end() || !agent::all_finite(state)) return;
  Heard& h = it->second;
  ++h.states;
  if (h.has_state && state.time_s <= h.time_s) return;
  h.has_state = true;
  h.time_s = state.time_s;
  h.z_square = state.state.z_square;
}

const ConnectivityWatch::Heard* ConnectivityWatch::find(std::uint16_t id) const {
  const auto it = agents_.find(id);
  return it == agents_.end() ? nullptr : &it->second;
}

bool ConnectivityWatch::has_round(std::uint16_t id, double round_time_s) const {
  const Heard* h = find(id);
  // The agent's own rule for "the same round" (RoundHoldback::due), seen from the other side.
  return h != nullptr && h->has_state && !agent::RoundHoldback::due(h->time_s, round_time_s);
}

void ConnectivityWatch::count_missed_round(std::uint16_t id) {
  const auto it = agents_.find(id);
  if (it != agents_.end()) ++it->second.missed_rounds;
}

double ConnectivityWatch::lambda2_estimate(std::uint16_t id) const {
  const Heard* h = find(id);
  if (h == nullptr || !h->has_state) return std::numeric_limits<double>::quiet_NaN();
  return ctrl::lambda2_from(h->params, h->z_square);
}

std::uint64_t ConnectivityWatch::states(std::uint16_t id) const {
  const Heard* h = find(id);
  return h == nullptr ? 0 : h->states;
}

std::uint64_t ConnectivityWatch::missed_rounds(std::uint16_t id) const {
  const Heard* h = find(id);
  return h == nullptr ? 0 : h->missed_rounds;
}

}  // namespace dfcov::sim
