#include "dfcov/agent/connectivity_conversions.hpp"

#include <cmath>

namespace dfcov::agent {

ctrl::ConnectivityMessage from_msg(const dfcov_msg_ConnectivityState& m) {
  ctrl::ConnectivityMessage c;
  c.source_id = m.source_id;
  c.time_s = m.time_s;
  c.x_m = m.x_m;
  c.y_m = m.y_m;
  c.state.x = m.state.x;
  c.state.z_mean = m.state.z_mean;
  c.state.w_mean = m.state.w_mean;
  c.state.z_square = m.state.z_square;
  c.state.w_square = m.state.w_square;
  return c;
}

dfcov_msg_ConnectivityState to_msg(const ctrl::ConnectivityMessage& c) {
  dfcov_msg_ConnectivityState m{};
  m.source_id = c.source_id;
  m.time_s = c.time_s;
  m.x_m = c.x_m;
  m.y_m = c.y_m;
  m.state.x = c.state.x;
  m.state.z_mean = c.state.z_mean;
  m.state.w_mean = c.state.w_mean;
  m.state.z_square = c.state.z_square;
  m.state.w_square = c.state.w_square;
  return m;
}

bool all_finite(const dfcov_msg_ConnectivityState& m) {
  return std::isfinite(m.time_s) && std::isfinite(m.x_m) && std::isfinite(m.y_m) && std::isfinite(m.state.x) &&
         std::isfinite(m.state.z_mean) && std::isfinite(m.state.w_mean) && std::isfinite(m.state.z_square) &&
         std::isfinite(m.state.w_square);
}

Verdict connectivity_verdict(const dfcov_msg_ConnectivityState& m, std::uint16_t own_id) {
  if (!all_finite(m)) return Verdict::not_finite;
  if (m.source_id == 0) return Verdict::bad_params;
  if (m.source_id == own_id) return Verdict::own_id;
  return Verdict::accepted;
}

Verdict connectivity_verdict(Status received) {
  switch (received) {
    case Status::ok: return Verdict::accepted;
    case Status::not_finite: return Verdict::not_finite;
    // More fresh neighbours than the estimator holds: the same as a full neighbour table.
    case Status::capacity_exceeded: return Verdict::table_full;
    default: return Verdict::bad_params;
  }
}

}  // namespace dfcov::agent
