#include "dfcov/agent/conversions.hpp"

#include <cmath>

namespace dfcov::agent {

static_assert(ctrl::kTileCells == dfcov_msg_kTileCells && ctrl::kTileOccupiedWords == dfcov_msg_kTileOccupiedWords,
              "the wire tile mirrors the controller's");

namespace {
bool finite(const dfcov_msg_AdfParams& a) {
  return std::isfinite(a.amplitude) && std::isfinite(a.sigma_x_m) && std::isfinite(a.sigma_y_m) &&
         std::isfinite(a.fov_slope_per_m) && std::isfinite(a.fov_angle_rad) && std::isfinite(a.radius_m) &&
         std::isfinite(a.window_sigmas);
}
}  // namespace

ctrl::AdfParams from_msg(const dfcov_msg_AdfParams& m) {
  ctrl::AdfParams a;
  a.kind = static_cast<ctrl::AdfKind>(m.kind);
  a.amplitude = m.amplitude;
  a.sigma_x_m = m.sigma_x_m;
  a.sigma_y_m = m.sigma_y_m;
  a.fov_slope_per_m = m.fov_slope_per_m;
  a.fov_angle_rad = m.fov_angle_rad;
  a.radius_m = m.radius_m;
  a.window_sigmas = m.window_sigmas;
  return a;
}

dfcov_msg_AdfParams to_msg(const ctrl::AdfParams& a) {
  dfcov_msg_AdfParams m{};
  m.kind = static_cast<std::uint8_t>(a.kind);
  m.amplitude = a.amplitude;
  m.sigma_x_m = a.sigma_x_m;
  m.sigma_y_m = a.sigma_y_m;
  m.fov_slope_per_m = a.fov_slope_per_m;
  m.fov_angle_rad = a.fov_angle_rad;
  m.radius_m = a.radius_m;
  m.window_sigmas = a.window_sigmas;
  return m;
}

NeighbourDescriptor from_msg(const dfcov_msg_AgentDescriptor& m) {
  NeighbourDescriptor d;
  d.id = m.agent_id;
  d.adf = from_msg(m.adf);
  d.dynamics = static_cast<ctrl::DynamicsKind>(m.dynamics);
  d.max_speed_mps = m.max_speed_mps;
  d.max_turn_radps = m.max_turn_radps;
  d.collision_radius_m = m.collision_radius_m;
  d.comms_radius_m = m.comms_radius_m;
  return d;
}

dfcov_msg_AgentDescriptor descriptor_msg(const ctrl::AgentConfig& c) {
  dfcov_msg_AgentDescriptor m{};
  m.agent_id = c.id;
  m.adf = to_msg(c.adf);
  m.dynamics = static_cast<std::uint8_t>(c.dynamics);
  m.max_speed_mps = c.limits.max_speed_mps;
  m.max_turn_radps = c.limits.max_turn_radps;
  m.collision_radius_m = c.radii.safety_m;
  m.comms_radius_m = c.radii.detection_m;
  return m;
}

NeighbourPose from_msg(const dfcov_msg_AgentPose& m) {
  NeighbourPose p;
  p.id = m.agent_id;
  p.time_s = m.time_s;
  p.pose = Pose{m.x_m, m.y_m, m.theta_rad};
  p.mode = m.mode;
  return p;
}

ctrl::CoverageSample from_msg(const dfcov_msg_CoverageSample& m) {
  ctrl::CoverageSample s;
  s.source_id = m.source_id;
  s.time_s = m.time_s;
  s.hold_s = m.hold_s;
  s.adf.params = from_msg(m.adf);
  s.adf.pose = Pose{m.x_m, m.y_m, m.theta_rad};
  return s;
}

dfcov_msg_CoverageSample to_msg(const ctrl::CoverageSample& s) {
  dfcov_msg_CoverageSample m{};
  m.source_id = s.source_id;
  m.time_s = s.time_s;
  m.hold_s = s.hold_s;
  m.x_m = s.adf.pose.x_m;
  m.y_m = s.adf.pose.y_m;
  m.theta_rad = s.adf.pose.theta_rad;
  m.adf = to_msg(s.adf.params);
  return m;
}

void from_msg(const dfcov_msg_CoverageTile& m, ctrl::CoverageTile& out) {
  out.source_id = m.source_id;
  out.time_s = m.time_s;
  out.tile_col = m.tile_col;
  out.tile_row = m.tile_row;
  out.coverage_per_count = m.coverage_per_count;
  for (std::size_t i = 0; i < out.counts.size(); ++i) out.counts[i] = m.counts[i];
  for (std::size_t w = 0; w < out.occupied.size(); ++w) out.occupied[w] = m.occupied[w];
}

void to_msg(const ctrl::CoverageTile& t, dfcov_msg_CoverageTile& out) {
  out.source_id = t.source_id;
  out.time_s = t.time_s;
  out.tile_col = t.tile_col;
  out.tile_row = t.tile_row;
  out.coverage_per_count = t.coverage_per_count;
  for (std::size_t i = 0; i < t.counts.size(); ++i) out.counts[i] = t.counts[i];
  for (std::size_t w = 0; w < t.occupied.size(); ++w) out.occupied[w] = t.occupied[w];
}

ctrl::WaypointClaim from_msg(const dfcov_msg_WaypointClaim& m) {
  ctrl::WaypointClaim c;
  c.source_id = m.source_id;
  c.time_s = m.time_s;
  c.x_m = m.x_m;
  c.y_m = m.y_m;
  c.active = wire_bool(m.active);
  return c;
}

dfcov_msg_WaypointClaim to_msg(const ctrl::WaypointClaim& c) {
  dfcov_msg_WaypointClaim m{};
  m.source_id = c.source_id;
  m.time_s = c.time_s;
  m.x_m = c.x_m;
  m.y_m = c.y_m;
  m.active = c.active;
  return m;
}

Pose from_msg(const dfcov_msg_MocapPose& m) { return Pose{m.x_m, m.y_m, m.theta_rad}; }

bool all_finite(const dfcov_msg_CoverageSample& m) {
  return std::isfinite(m.time_s) && std::isfinite(m.hold_s) && std::isfinite(m.x_m) && std::isfinite(m.y_m) &&
         std::isfinite(m.theta_rad) && finite(m.adf);
}
bool all_finite(const dfcov_msg_CoverageTile& m) {
  return std::isfinite(m.time_s) && std::isfinite(m.coverage_per_count);
}
bool all_finite(const dfcov_msg_WaypointClaim& m) {
  return std::isfinite(m.time_s) && std::isfinite(m.x_m) && std::isfinite(m.y_m);
}
bool all_finite(const dfcov_msg_MocapPose& m) {
  return std::isfinite(m.time_s) && std::isfinite(m.x_m) && std::isfinite(m.y_m) && std::isfinite(m.theta_rad);
}

}  // namespace dfcov::agent
