#include "dfcov/agent/mission_decoder.hpp"

#include <cmath>

#include "dfcov/agent/conversions.hpp"

namespace dfcov::agent {

namespace {

bool finite_mission(const dfcov_msg_Mission& m) {
  const double values[] = {m.uniform_level, m.sinusoid_amplitude, m.sinusoid_wavenumber_per_m, m.sinusoid_offset,
                           m.required_coverage, m.decay_rate_per_s, m.relative_offset, m.gain_coverage,
                           m.gain_collision, m.gain_waypoint, m.origin_x_m, m.origin_y_m, m.cell_m};
  for (const double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

Status decode_mission(const dfcov_msg_Mission& m, DecodedMission& out) {
  if (!finite_mission(m)) return Status::not_finite;
  if (m.task_kind > static_cast<std::uint8_t>(ctrl::TaskKind::persistent) ||
      m.density_source > static_cast<std::uint8_t>(ctrl::DensitySource::raster) ||
      m.error_kind > static_cast<std::uint8_t>(ctrl::ErrorKind::relative)) {
    return Status::invalid_argument;
  }
  if (m.target_count > ctrl::kMaxTargets || m.target_count > dfcov_msg_kMaxTargets) return Status::capacity_exceeded;

  DecodedMission d;
  d.mission_id = m.mission_id;
  ctrl::TaskSpec& task = d.mission.task;
  task.kind = static_cast<ctrl::TaskKind>(m.task_kind);
  task.uniform_level = m.uniform_level;
  task.density_source = static_cast<ctrl::DensitySource>(m.density_source);
  task.sinusoid.amplitude = m.sinusoid_amplitude;
  task.sinusoid.wavenumber_per_m = m.sinusoid_wavenumber_per_m;
  task.sinusoid.offset = m.sinusoid_offset;
  for (std::uint8_t i = 0; i < m.target_count; ++i) {
    const dfcov_msg_Target& t = m.targets[i];
    if (!std::isfinite(t.x_m) || !std::isfinite(t.y_m)) return Status::not_finite;
    ctrl::Target target;
    target.x_m = t.x_m;
    target.y_m = t.y_m;
    target.descriptor = from_msg(t.descriptor);
    if (!is_ok(task.targets.push_back(target))) return Status::capacity_exceeded;
  }
  task.required_coverage = m.required_coverage;
  task.decay_rate_per_s = m.decay_rate_per_s;
  d.mission.cost.error_kind = static_cast<ctrl::ErrorKind>(m.error_kind);
  d.mission.cost.relative_offset = m.relative_offset;
  d.mission.cost.penalty_exponent = m.penalty_exponent;
  d.gains.coverage = m.gain_coverage;
  d.gains.collision = m.gain_collision;
  d.gains.waypoint = m.gain_waypoint;
  if (d.gains.coverage < 0.0 || d.gains.collision < 0.0 || d.gains.waypoint < 0.0) return Status::invalid_argument;
  d.grid.origin_x_m = m.origin_x_m;
  d.grid.origin_y_m = m.origin_y_m;
  d.grid.cell_m = m.cell_m;
  d.grid.cols = m.cols;
  d.grid.rows = m.rows;
  Status s = d.grid.validate(ctrl::kMaxMapCells);
  if (is_ok(s)) s = ctrl::validate(task);
  if (is_ok(s)) s = ctrl::validate(d.mission.cost);
  if (!is_ok(s)) return s;
  d.raster = task.kind == ctrl::TaskKind::static_density && task.density_source == ctrl::DensitySource::raster;
  d.density_tile_count = m.density_tile_count;
  if (d.raster && d.density_tile_count == 0) return Status::invalid_argument;
  out = d;
  return Status::ok;
}

}  // namespace dfcov::agent
