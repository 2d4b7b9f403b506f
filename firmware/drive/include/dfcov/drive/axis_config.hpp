#pragma once
// What the firmware needs to know about one ODrive axis.
#include <cstdint>

#include "dfcov/common/can/odrive_can_simple.hpp"
#include "dfcov/common/status.hpp"

namespace dfcov::drive {

struct AxisConfig {
  std::uint8_t node_id = 0;
  // 3.5 missed heartbeats at 10 Hz: one late frame is jitter, three are a dead drive.
  double heartbeat_timeout_s = 0.35;
  // From start() to a heartbeat reporting closed loop without error.
  double bringup_timeout_s = 2.0;
  // Encoder estimates arrive at 100 Hz; older than this the feedback is not used.
  double encoder_timeout_s = 0.1;
  // A running axis whose drive still sends heartbeats but whose encoder estimates stopped:
  // when a heartbeat arrives more than this after the last estimate (or after the axis
  // entered running, if none came since), the axis faults as encoder_stale. 3 periods of
  // 100 Hz plus 2 of margin. Gated by a heartbeat, so a drive that falls silent altogether is
  // still reported as drive_silent after heartbeat_timeout_s.
  double encoder_stale_timeout_s = 0.05;
  // A faulted, estopped or stopped axis is sent the stop sequence (Set_Input_Vel 0 with zero
  // torque feed-forward, then Set_Axis_State idle) at its first poll in that state and then
  // again at the first poll at least this long after the last one (the heartbeat period:
  // 2 frames per axis at 10 Hz however fast the loop polls).
  double stop_resend_period_s = 0.1;
  // No default on purpose: a motor's safe speed is a property of the robot, not of this code.
  double max_speed_revps = 0.0;
  std::uint32_t input_mode = can::kInputModePassthrough;
};

// ok, or invalid_argument (node id above 63, unknown input mode, a limit ≤ 0) / not_finite.
Status validate(const AxisConfig& config);

// The bring-up request is repeated at this period until the drive confirms it.
inline constexpr double kBringupResendPeriod_s = 0.5;

}  // namespace dfcov::drive
