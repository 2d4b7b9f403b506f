#include "dfcov/drive/axis_config.hpp"

#include <cmath>

namespace dfcov::drive {

Status validate(const AxisConfig& config) {
  if (config.node_id > can::kMaxNodeId) return Status::invalid_argument;
  if (config.input_mode != can::kInputModePassthrough && config.input_mode != can::kInputModeVelocityRamp) {
    return Status::invalid_argument;
  }
  const double values[] = {config.heartbeat_timeout_s,     config.bringup_timeout_s,
                           config.encoder_timeout_s,       config.encoder_stale_timeout_s,
                           config.stop_resend_period_s,    config.max_speed_revps};
  for (const double value : values) {
    if (!std::isfinite(value)) return Status::not_finite;
    if (value <= 0.0) return Status::invalid_argument;
  }
  return Status::ok;
}

}  // namespace dfcov::drive
