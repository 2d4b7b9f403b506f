#pragma once
// What the firmware needs to know about one ODrive axis.
#include <cstdint>

#include "dfcov/common/can/odrive_can_simple.hpp"
#include "dfcov/common/status.hpp"
#include "dfcov/drive/odrive_sdo.hpp"

namespace dfcov::drive {

// What bring-up does about the drive's own watchdog. An ODrive leaves the factory with it off
// (enable_watchdog false, watchdog_timeout 0): a drive whose firmware stops talking then keeps
// its last set-point for ever, so the firmware does not rely on it having been set.
enum class WatchdogPolicy : std::uint8_t {
  // Write watchdog_timeout, then enable_watchdog, read both back, and ask for closed loop only
  // once the drive has answered with the values written. Not confirmed within
  // bringup_timeout_s: faulted as watchdog_unverified.
  require_verified = 0,
  // Send nothing about it: the drive's saved configuration must enable its watchdog. For drives
  // that cannot answer endpoint reads; the firmware cannot tell whether it is on.
  trust_drive_config = 1,
};

// How the axis is driven. velocity: the drive's velocity loop follows a wheel speed (first-order
// robots). torque: the drive's current loop applies a wheel torque and the firmware closes the
// loop itself (robots with mass: a double-integrator or dynamic unicycle base).
enum class ControlMode : std::uint8_t { velocity = 0, torque = 1 };

// ODrive's Control_Mode for Set_Controller_Mode.
std::uint32_t odrive_control_mode(ControlMode mode);

// Bounds conflict_windows (AxisConfig).
inline constexpr std::uint32_t kMaxConflictWindows = 16;

// Bounds the recovery history an axis keeps (recovery_max_attempts must not exceed it).
inline constexpr std::uint32_t kMaxRecoveryAttempts = 8;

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
  // The rates the drive is configured to send at (ODrive's axis0.config.can.heartbeat_msg_rate_ms
  // = 100 and encoder_msg_rate_ms = 10, its defaults) and the node-conflict rule built on them.
  // One drive sends about conflict_window_s / period frames of a kind in a window. More than 1.5
  // times that many (15 heartbeats or 150 estimates a second, with the defaults) in each of
  // conflict_windows consecutive windows is not one drive: two drives configured with this node
  // id, or a node babbling with its ids. The axis faults as node_conflict. A single crowded
  // window is not enough, because one drive's frames held back by a stall (the sender's, the
  // bus's or this host's) and then delivered at once crowd the window they land in; only a
  // second sender keeps every window crowded. A twin is caught 2–3 windows after it starts.
  // The windows are counted on the frames' receive times; conflict_window_s must be at least
  // twice either period.
  double heartbeat_period_s = 0.1;
  double encoder_period_s = 0.01;
  double conflict_window_s = 1.0;
  std::uint32_t conflict_windows = 3;
  // A faulted, estopped or stopped axis is sent the stop sequence (Set_Input_Vel 0 with zero
  // torque feed-forward, then Set_Axis_State idle) at its first poll in that state and then
  // again at the first poll at least this long after the last one (the heartbeat period:
  // 2 frames per axis at 10 Hz however fast the loop polls).
  double stop_resend_period_s = 0.1;
  WatchdogPolicy watchdog_policy = WatchdogPolicy::require_verified;
  // The drive idles its motor this long after the last frame it heard from us: five periods of
  // the agent's 0.05 s loop, so a late tick is no trip and a dead loop coasts at most 0.25 s.
  double drive_watchdog_timeout_s = 0.25;
  // Where that drive's firmware release keeps axis0.config.watchdog_timeout (float) and
  // axis0.config.enable_watchdog (bool); see odrive_sdo.hpp.
  std::uint16_t watchdog_timeout_endpoint = kEndpointWatchdogTimeout;
  std::uint16_t enable_watchdog_endpoint = kEndpointEnableWatchdog;
  // Recovery from faults (not from estop or stop()): a faulted axis is cleared and brought up
  // again recovery_backoff_s after the fault, the delay doubling with every recovery already
  // made in the last recovery_window_s; a fault that finds recovery_max_attempts of them in
  // that window stays faulted (recovery_exhausted) until clear_errors_and_restart(). 0: never.
  // A node_conflict is never recovered automatically (axis_driver.hpp).
  std::uint32_t recovery_max_attempts = 3;
  double recovery_window_s = 60.0;
  double recovery_backoff_s = 1.0;
  // No default on purpose: a motor's safe speed is a property of the robot, not of this code.
  double max_speed_revps = 0.0;
  // Velocity mode only; torque mode is always passthrough (a ramp would delay the torque the
  // firmware's own loop asked for).
  std::uint32_t input_mode = can::kInputModePassthrough;

  ControlMode control_mode = ControlMode::velocity;
  // Torque mode: every set-point is clamped to ±max_torque_nm when sent. No default, as for
  // max_speed_revps; required (> 0) in torque mode, unused in velocity mode.
  double max_torque_nm = 0.0;
  // Torque mode's stop. Zero torque does not stop a wheel that carries mass, so an axis that
  // was running is first braked: velocity control at zero speed (the drive's own loop, within
  // its current limit), until a fresh encoder estimate reads at most rest_speed_revps or
  // brake_timeout_s has passed, and only then idled. See axis_driver.hpp.
  double brake_timeout_s = 2.0;
  double rest_speed_revps = 0.05;
};

// The two rules that bind the drives' send periods, for validate() and for the readers of the
// settings they come from. A node-conflict window shorter than two periods would make its count
// hang on where the frames fall in it; a heartbeat timeout shorter than two heartbeat periods
// would make a healthy drive silent after one late heartbeat.
constexpr double longest_send_period_s(double conflict_window_s) { return 0.5 * conflict_window_s; }
constexpr double shortest_heartbeat_timeout_s(double heartbeat_period_s) { return 2.0 * heartbeat_period_s; }

// ok, or invalid_argument (node id above 63, unknown mode, a ramp in torque mode, a limit ≤ 0,
// a node-conflict window shorter than two periods, a heartbeat timeout shorter than two
// heartbeat periods, conflict_windows outside 1..kMaxConflictWindows) / not_finite.
Status validate(const AxisConfig& config);

// The most frames of one kind a window may hold and still be one drive's: 1.5 times what one
// drive sending every period_s sends in window_s, rounded down.
std::uint32_t node_conflict_limit(double window_s, double period_s);

// For drives configured to send at other rates than ODrive's defaults: sets both periods, and
// the encoder timeouts that follow from the estimate rate as the defaults do from 100 Hz
// (encoder_stale_timeout_s 5 periods, encoder_timeout_s 10). heartbeat_timeout_s stays the
// caller's; validate() wants it at least twice heartbeat_period_s.
void set_send_periods(AxisConfig& config, double heartbeat_period_s, double encoder_period_s);
inline constexpr double kEncoderStalePeriods = 5.0;
inline constexpr double kEncoderFreshPeriods = 10.0;

// The bring-up request is repeated at this period until the drive confirms it.
inline constexpr double kBringupResendPeriod_s = 0.5;

}  // namespace dfcov::drive
