#include "dfcov/drive/axis_config.hpp"

#include <cmath>

namespace dfcov::drive {

Status validate(const AxisConfig& config) {
  if (config.node_id > can::kMaxNodeId) return Status::invalid_argument;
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
                           config.recovery_backoff_s};
  for (const double value : values) {
    if (!std::isfinite(value)) return Status::not_finite;
    if (value <= 0.0) return Status::invalid_argument;
  }
  return Status::ok;
}

}  // namespace dfcov::drive
