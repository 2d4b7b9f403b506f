#include "dfcov/drive/axis_config.hpp"

#include <cmath>

namespace dfcov::drive {

std::uint32_t odrive_control_mode(ControlMode mode) {
  return mode == ControlMode::torque ? can::kControlModeTorque : can::kControlModeVelocity;
}

namespace {

Status positive(double value) {
  if (!std::isfinite(value)) return Status::not_finite;
  return value > 0.0 ? Status::ok : Status::invalid_argument;
}

Status validate_torque_mode(const AxisConfig& config) {
  if (config.control_mode == ControlMode::velocity) return Status::ok;
  if (config.control_mode != ControlMode::torque) return Status::invalid_argument;
  if (config.input_mode != can::kInputModePassthrough) return Status::invalid_argument;
  return positive(config.max_torque_nm);
}

}  // namespace

std::uint32_t node_conflict_limit(double window_s, double period_s) {
  // Finite and positive inputs (validate checks them first); capped so a bad pair cannot
  // overflow the conversion.
  const double allowed = std::floor(1.5 * window_s / period_s);
  if (!(allowed < 1e6)) return 1000000u;
  return static_cast<std::uint32_t>(allowed);
}

void set_send_periods(AxisConfig& config, double heartbeat_period_s, double encoder_period_s) {
  config.heartbeat_period_s = heartbeat_period_s;
  config.encoder_period_s = encoder_period_s;
  config.encoder_stale_timeout_s = kEncoderStalePeriods * encoder_period_s;
  config.encoder_timeout_s = kEncoderFreshPeriods * encoder_period_s;
}

Status validate(const AxisConfig& config) {
  if (config.node_id > can::kMaxNodeId) return Status::invalid_argument;
  if (const Status s = validate_torque_mode(config); !is_ok(s)) return s;
  if (config.input_mode != can::kInputModePassthrough && config.input_mode != can::kInputModeVelocityRamp) {
    return Status::invalid_argument;
  }
  if (config.watchdog_policy != WatchdogPolicy::require_verified &&
      config.watchdog_policy != WatchdogPolicy::trust_drive_config) {
    return Status::invalid_argument;
  }
  // No property has endpoint id 0 (flat_endpoints.json starts at 1); one id for both would
  // verify one value twice.
  if (config.watchdog_timeout_endpoint == 0 || config.enable_watchdog_endpoint == 0 ||
      config.watchdog_timeout_endpoint == config.enable_watchdog_endpoint) {
    return Status::invalid_argument;
  }
  if (config.recovery_max_attempts > kMaxRecoveryAttempts) return Status::invalid_argument;
  const double values[] = {config.heartbeat_timeout_s,     config.bringup_timeout_s,
                           config.encoder_timeout_s,       config.encoder_stale_timeout_s,
                           config.stop_resend_period_s,    config.max_speed_revps,
                           config.drive_watchdog_timeout_s, config.recovery_window_s,
                           config.recovery_backoff_s,      config.brake_timeout_s,
                           config.rest_speed_revps,        config.heartbeat_period_s,
                           config.encoder_period_s,        config.conflict_window_s};
  for (const double value : values) {
    if (const Status s = positive(value); !is_ok(s)) return s;
  }
  if (std::fmax(config.heartbeat_period_s, config.encoder_period_s) > longest_send_period_s(config.conflict_window_s)) {
    return Status::invalid_argument;
  }
  if (config.heartbeat_timeout_s < shortest_heartbeat_timeout_s(config.heartbeat_period_s)) return Status::invalid_argument;
  if (config.conflict_windows < 1u || config.conflict_windows > kMaxConflictWindows) return Status::invalid_argument;
  return Status::ok;
}

}  // namespace dfcov::drive
