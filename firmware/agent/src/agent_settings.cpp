#include "dfcov/agent/agent_settings.hpp"

#include <cmath>

namespace dfcov::agent {

namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

Status validate_can(const CanSettings& can) {
  if (can.ideal()) return Status::ok;
  const std::size_t wheels = can.base == BaseKindSetting::mecanum ? 4u : 2u;
  if (can.nodes.size() != wheels) return Status::invalid_argument;
  for (std::size_t i = 0; i < can.nodes.size(); ++i) {
    if (can.nodes[i] > 63) return Status::invalid_argument;
    for (std::size_t j = 0; j < i; ++j) {
      if (can.nodes[i] == can.nodes[j]) return Status::invalid_argument;
    }
  }
  const bool geometry_ok = can.base == BaseKindSetting::mecanum
                               ? positive(can.half_wheelbase_m) && positive(can.half_track_m)
                               : positive(can.track_width_m);
  if (!geometry_ok || !positive(can.wheel_radius_m) || !positive(can.max_wheel_revps) ||
      !positive(can.heartbeat_timeout_s) || !positive(can.heartbeat_period_s) || !positive(can.encoder_period_s)) {
    return Status::invalid_argument;
  }
  if (can.heartbeat_timeout_s < drive::shortest_heartbeat_timeout_s(can.heartbeat_period_s) ||
      std::fmax(can.heartbeat_period_s, can.encoder_period_s) >
          drive::longest_send_period_s(drive::AxisConfig{}.conflict_window_s)) {
    return Status::invalid_argument;
  }
  if (can.control_mode == drive::ControlMode::torque && !positive(can.max_wheel_torque_nm)) {
    return Status::invalid_argument;
  }
  return Status::ok;
}

}  // namespace

BaseKindSetting base_kind_for(ctrl::DynamicsKind dynamics) {
  const bool differential =
      dynamics == ctrl::DynamicsKind::unicycle || dynamics == ctrl::DynamicsKind::dynamic_unicycle;
  return differential ? BaseKindSetting::differential : BaseKindSetting::mecanum;
}

drive::BaseGeometry geometry_of(const CanSettings& can) {
  drive::BaseGeometry g;
  g.kind = can.base == BaseKindSetting::mecanum ? drive::BaseKind::mecanum : drive::BaseKind::differential;
  g.wheel_radius_m = can.wheel_radius_m;
  g.track_width_m = can.track_width_m;
  g.half_wheelbase_m = can.half_wheelbase_m;
  g.half_track_m = can.half_track_m;
  return g;
}

drive::AxisConfig axis_config_of(const CanSettings& can, std::size_t wheel) {
  drive::AxisConfig axis;
  axis.node_id = can.nodes[wheel];
  axis.max_speed_revps = can.max_wheel_revps;
  axis.heartbeat_timeout_s = can.heartbeat_timeout_s;
  drive::set_send_periods(axis, can.heartbeat_period_s, can.encoder_period_s);
  axis.watchdog_policy = can.watchdog;
  axis.drive_watchdog_timeout_s = can.drive_watchdog_timeout_s;
  axis.watchdog_timeout_endpoint = can.watchdog_timeout_endpoint;
  axis.enable_watchdog_endpoint = can.enable_watchdog_endpoint;
  axis.recovery_max_attempts = can.recovery_max_attempts;
  axis.control_mode = can.control_mode;
  axis.max_torque_nm = can.max_wheel_torque_nm;
  return axis;
}

drive::ControlMode control_mode_for(ctrl::DynamicsKind dynamics) {
  return ctrl::is_second_order(dynamics) ? drive::ControlMode::torque : drive::ControlMode::velocity;
}

Status validate(const AgentSettings& settings) {
  if (!positive(settings.period_s)) return Status::invalid_argument;
  if (!std::isfinite(settings.comms.range_m) || settings.comms.range_m < 0.0) return Status::invalid_argument;
  if (!positive(settings.comms.neighbour_timeout_s)) return Status::invalid_argument;
  if (settings.comms.tiles_per_tick < 0 || settings.comms.tiles_per_tick > kMaxTilesPerTick) return Status::invalid_argument;
  if (settings.comms.wait_for_neighbours > kMaxWaitForNeighbours) return Status::invalid_argument;
  const OverrunPolicy& o = settings.overrun;
  if (o.hold_after_ticks < 0 || o.hold_after_ticks > kMaxOverrunTicks || o.release_after_ticks < 1 ||
      o.release_after_ticks > kMaxOverrunTicks) {
    return Status::invalid_argument;
  }
  // Lockstep ticks are the simulator's steps: it has no wall clock of its own.
  if (settings.time.base == TimeBase::wall && settings.clock != ClockKind::monotonic) return Status::invalid_argument;
  if (!std::isfinite(settings.time.max_clock_error_s) || settings.time.max_clock_error_s < 0.0 ||
      settings.time.max_clock_error_s > kMaxClockError_s) {
    return Status::invalid_argument;
  }
  if (!is_finite(settings.start)) return Status::not_finite;
  if (settings.robot.id != settings.agent_id || settings.robot.period_s != settings.period_s) {
    return Status::invalid_argument;
  }
  // A unicycle is a differential base, a single integrator a mecanum one (docs/processes.md);
  // with mass, the same bases in torque mode (docs/agent.md).
  if (!settings.can.ideal()) {
    if (settings.can.base != base_kind_for(settings.robot.dynamics)) return Status::invalid_argument;
    if (settings.can.control_mode != control_mode_for(settings.robot.dynamics)) return Status::invalid_argument;
  }
  const Status s = validate_can(settings.can);
  if (!is_ok(s)) return s;
  return ctrl::validate(settings.robot);
}

}  // namespace dfcov::agent
