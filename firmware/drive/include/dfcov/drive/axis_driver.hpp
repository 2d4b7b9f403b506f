#pragma once
// One ODrive axis as the firmware sees it: a state machine fed by the drive's heartbeats and
// encoder estimates (on_message) and by the control loop (poll), which queues the frames to send.
//
//   off ──start──▶ bringing_up ──heartbeat(state 8, error 0)──▶ running
//                      │ not confirmed in bringup_timeout_s          │ error heartbeat / silence /
//                      ▼                                             ▼ stale encoder estimates
//                   faulted ◀────────────────────────────────────────┘
//                      └──after the recovery delay (bounded, see AxisConfig)──▶ bringing_up
//                         (not after node_conflict: held until clear_errors_and_restart)
//   any ──estop──▶ estopped          faulted | estopped ──clear_errors_and_restart──▶ bringing_up
//   bringing_up | running | off ──stop──▶ off (stopped)       faulted | estopped ──stop──▶ same
//
// Bring-up has two steps. With WatchdogPolicy::require_verified it first writes the drive's
// watchdog timeout and enable flag and reads both back (RxSdo/TxSdo, odrive_sdo.hpp), repeated
// every kBringupResendPeriod_s; only when both answers carry the values written does it ask for
// velocity control and closed loop. Every bring-up does this again, because a drive that
// rebooted has its saved configuration back.
//
// Requests (start, stop, estop, restart) change the state at once; their frames go out on the
// next poll, and a one-shot frame stays pending until the outbox accepts it.
//
// A drive's watchdog stops it when our frames stop, so a running axis gets its set-point on
// every poll; a bringing-up axis gets a zero set-point on every poll too, so the drive enters
// closed loop at rest (ODrive keeps the last input velocity it was sent) and its watchdog is
// fed from the moment it does.
//
// Fail-safe: an axis that is not healthy (faulted for any reason, estopped, or off after
// stop()) is sent the stop sequence — Set_Input_Vel 0 (torque feed-forward 0), then
// Set_Axis_State idle — at the first poll in that state and then every stop_resend_period_s,
// for as long as it stays there: whatever made it unhealthy, the drive is told to stand still
// and let go. These frames and Estop are urgent (FrameOutbox::push_urgent): they go out ahead of
// every set-point in the outbox and replace this node's pending set-points. An axis that was
// never started is ours to command only after start() or stop(): it is sent nothing.
//
// Torque mode (AxisConfig::control_mode). Bring-up asks for Set_Controller_Mode(torque,
// passthrough) and streams Set_Input_Torque 0 instead of Set_Input_Vel 0; a running axis
// streams its torque set-point (clamped to ±max_torque_nm) on every poll, which also feeds the
// drive's watchdog. Every supervision rule above is the same. What differs is how it stops:
// zero torque lets a wheel that carries mass roll on, and idle lets it coast. So
//  - hold_still() (the robot base's "zero" when a command timed out or another axis is not
//    running) keeps a running axis in closed loop but under the drive's velocity loop at zero
//    speed: Set_Input_Vel(0, torque 0) — which zeroes the torque input in either mode — then
//    Set_Controller_Mode(velocity, passthrough). The next set_torque() switches back: mode
//    torque first, then the torque set-point, so no torque ever acts as a velocity feed-forward.
//  - the stop sequence of an axis that was running, leaving on stop() or encoder_stale (the
//    drive still answers and controls), begins with a brake: those two frames, urgent, on every
//    poll, until a fresh estimate reads |v| ≤ rest_speed_revps or brake_timeout_s has passed;
//    then the stop sequence of velocity mode (zero, idle) as above. Estop, drive_error and
//    drive_silent idle at once: the drive has disarmed, or cannot be told; idle (coasting) is
//    what the drive itself does on an error, an estop or a watchdog expiry.
// The drive's Get_Iq and Get_Torques frames, if its configuration sends them, are kept as
// torque_feedback().
//
// Node conflict. CAN Simple carries no sender: a frame with this node id is taken as this
// drive's. Two drives configured with one node id (or a node babbling with its ids) show as
// more heartbeats or encoder estimates than one drive sends: more than 1.5 times window / period
// of either in each of several consecutive windows (AxisConfig: 15 heartbeats or 150 estimates a
// second, three seconds running). Counted in every state; a bringing-up or running axis then
// faults as node_conflict, which no automatic recovery clears (a configuration
// error does not go away by itself; two drives obeying one id's set-points move two wheels with
// one wheel's command): the axis stays faulted, with the stop sequence, until
// clear_errors_and_restart(), which re-faults at the next frame while the conflict lasts.
#include <array>
#include <cstdint>

#include "dfcov/common/can/odrive_can_simple.hpp"
#include "dfcov/common/status.hpp"
#include "dfcov/drive/axis_config.hpp"
#include "dfcov/drive/frame_outbox.hpp"
#include "dfcov/drive/odrive_sdo.hpp"

namespace dfcov::drive {

enum class AxisState : std::uint8_t { off, bringing_up, running, faulted, estopped };

enum class FaultReason : std::uint8_t {
  none,
  bringup_timeout,  // no closed-loop confirmation within bringup_timeout_s
  drive_error,      // a heartbeat with axis_error ≠ 0 or a state other than closed loop
  drive_silent,     // no heartbeat for heartbeat_timeout_s while running
  encoder_stale,    // heartbeats go on, but no encoder estimate for encoder_stale_timeout_s
  watchdog_unverified,  // the drive did not confirm its watchdog settings within bringup_timeout_s
  node_conflict,        // more heartbeats or estimates of this node id than one drive sends
};

const char* axis_state_name(AxisState state);
const char* fault_reason_name(FaultReason reason);

struct AxisCounters {
  std::uint32_t heartbeats = 0;      // accepted heartbeats
  std::uint32_t encoder_frames = 0;  // accepted encoder estimates
  std::uint32_t rejected = 0;        // other node, non-finite value or receive time
  std::uint32_t ignored = 0;         // robot → drive commands seen on the bus (not ours to act on)
  std::uint32_t faults = 0;          // transitions into faulted
  std::uint32_t stop_sequences = 0;  // stop sequences (zero set-point + idle request) queued
  std::uint32_t sdo_replies = 0;     // accepted TxSdo answers
  std::uint32_t watchdog_mismatches = 0;  // answers with another value than the one written
  std::uint32_t recoveries = 0;      // automatic clear-and-restart after a fault
  std::uint32_t iq_frames = 0;       // accepted Get_Iq readbacks
  std::uint32_t torque_frames = 0;   // accepted Get_Torques readbacks
  std::uint32_t brakes = 0;          // torque mode: stop sequences that began with a brake
  std::uint32_t brake_timeouts = 0;  // ... that idled after brake_timeout_s, not at rest
  std::uint32_t mode_switches = 0;   // torque mode: Set_Controller_Mode sent while running
  std::uint32_t crowded_frames = 0;  // heartbeats / estimates received while the node-conflict rule held
};

// Counts the frames of one kind in consecutive windows of receive time, for the node-conflict
// rule (AxisConfig): fixed size, whatever the rate.
class FrameRateWindows {
 public:
  // Counts a frame received at t_s; true when the `windows` windows just before the one it falls
  // in each held more than `limit` frames, or that one does too and completes the run. A receive
  // time before the current window (a clock stepped back) starts the count over.
  bool record(double t_s, double window_s, std::uint32_t limit, std::uint32_t windows);

 private:
  bool started_ = false;
  double start_s_ = 0.0;
  std::uint32_t count_ = 0;
  std::uint32_t crowded_before_ = 0;  // consecutive crowded windows just before this one
};

// What a torque-mode drive reports of its current loop (Get_Iq) and torque (Get_Torques).
struct TorqueFeedback {
  double iq_setpoint_a = 0.0;
  double iq_measured_a = 0.0;
  double iq_rx_time_s = 0.0;
  std::uint32_t iq_sequence = 0;  // increments with every accepted Get_Iq
  double torque_target_nm = 0.0;
  double torque_estimate_nm = 0.0;
  double torques_rx_time_s = 0.0;
  std::uint32_t torques_sequence = 0;  // increments with every accepted Get_Torques
};

struct AxisFeedback {
  double position_rev = 0.0;
  double velocity_revps = 0.0;
  double rx_time_s = 0.0;
  // Increments with every accepted encoder estimate: a consumer can tell a new reading from
  // the one it already used.
  std::uint32_t sequence = 0;
};

class AxisDriver {
 public:
  Status configure(const AxisConfig& config);
  bool configured() const { return configured_; }
  const AxisConfig& config() const { return config_; }

  // off → bringing_up (no-op while bringing up or running). From faulted or estopped:
  // invalid_argument, use clear_errors_and_restart.
  Status start(double now_s);
  // Every state: the stop sequence (Set_Input_Vel 0, then Set_Axis_State idle) at the next poll
  // and every stop_resend_period_s after it. bringing_up | running | off → off (stopped);
  // faulted and estopped keep their state and reason (they get the stop sequence anyway).
  Status stop(double now_s);
  // Any state → estopped; Estop is sent once.
  Status estop(double now_s);
  // Any state → bringing_up, preceded by Clear_Errors.
  Status clear_errors_and_restart(double now_s);

  // Rejects other node ids (unknown_id) and non-finite values or times (not_finite); both counted.
  Status on_message(const can::Message& message, double rx_time_s);
  // Endpoint answers (TxSdo); requests of another client on the bus are counted as ignored.
  Status on_sdo(const SdoMessage& message, double rx_time_s);

  // Wheel set-point used while running; clamped to ±max_speed_revps when sent. Reset to 0 by
  // every state change.
  Status set_velocity(double velocity_revps);
  double velocity_setpoint_revps() const { return setpoint_revps_; }
  // Torque mode: the wheel torque used while running, clamped to ±max_torque_nm when sent; ends
  // a hold_still(). Reset to 0 by every state change. invalid_argument in velocity mode (and
  // set_velocity in torque mode).
  Status set_torque(double torque_nm);
  double torque_setpoint_nm() const { return setpoint_nm_; }
  // Actively at rest until the next set-point: velocity mode, a zero set-point; torque mode, the
  // drive's velocity loop at zero speed (see above).
  void hold_still();
  bool holding_still() const { return hold_requested_; }
  // Torque mode: the stop sequence is still in its brake phase.
  bool braking() const { return braking_; }

  // Applies the timeouts (bring-up, heartbeat silence, stale encoder estimates) at now_s. poll
  // calls it first; the robot base calls it for every axis before deciding the set-points.
  void update(double now_s);
  // update(now_s), then queues this axis's frames. capacity_exceeded if any frame was dropped.
  Status poll(double now_s, FrameOutbox& outbox);

  AxisState state() const { return state_; }
  bool running() const { return state_ == AxisState::running; }
  FaultReason fault_reason() const { return fault_reason_; }
  // The error bits of the heartbeat that faulted the axis (or the last one seen in bring-up).
  std::uint32_t fault_axis_error() const { return fault_axis_error_; }
  std::uint8_t last_reported_state() const { return last_reported_state_; }
  // Faulted, estopped, or off after stop(): the axis is being sent the stop sequence.
  bool holding_stopped() const;
  // This bring-up has seen the drive confirm its watchdog settings (always true with
  // WatchdogPolicy::trust_drive_config).
  bool watchdog_ready() const;
  // Faulted and waiting for its automatic recovery, at recovery_due_s().
  bool recovery_pending() const { return recovery_scheduled_; }
  double recovery_due_s() const { return next_recovery_s_; }
  // A fault found the recovery budget spent: the axis stays faulted until
  // clear_errors_and_restart().
  bool recovery_exhausted() const { return recovery_exhausted_; }

  bool has_feedback() const { return feedback_.sequence > 0; }
  const AxisFeedback& feedback() const { return feedback_; }
  // False before the first estimate and once the last one is older than encoder_timeout_s.
  bool feedback_fresh(double now_s) const;
  const TorqueFeedback& torque_feedback() const { return torque_feedback_; }

  const AxisCounters& counters() const { return counters_; }

 private:
  void enter(AxisState state, double now_s);
  void fault(FaultReason reason, std::uint32_t axis_error, double now_s);
  void schedule_recovery(double now_s);
  std::uint32_t recoveries_within_window(double now_s) const;
  void cancel_recovery();
  Status send_watchdog_config(FrameOutbox& outbox);
  // Whether a received frame is ours and usable at all (configured, our node, a finite time).
  Status accept_frame(std::uint8_t node_id, double rx_time_s);
  void on_heartbeat(const can::Message& message, double rx_time_s);
  // The node-conflict rule for a frame of one kind, counted in `windows`: more than `limit` a window.
  void check_conflict(FrameRateWindows& windows, std::uint32_t limit, double rx_time_s);
  Status send(FrameOutbox& outbox, const can::Message& message);
  Status send_velocity(FrameOutbox& outbox, double velocity_revps);
  Status send_torque(FrameOutbox& outbox, double torque_nm);
  Status send_zero_setpoint(FrameOutbox& outbox);
  can::Message mode_message(ControlMode mode) const;
  bool torque_mode() const { return config_.control_mode == ControlMode::torque; }
  void on_readback(const can::Message& message, double rx_time_s);
  void begin_brake_if_running(double now_s);
  Status poll_brake(double now_s, FrameOutbox& outbox);
  Status poll_running_torque(FrameOutbox& outbox);
  Status send_state(FrameOutbox& outbox, std::uint32_t axis_state);
  Status send_stop_sequence(FrameOutbox& outbox);
  Status poll_bringup(double now_s, FrameOutbox& outbox);
  double encoder_reference_s() const;

  AxisConfig config_{};
  bool configured_ = false;
  AxisState state_ = AxisState::off;
  FaultReason fault_reason_ = FaultReason::none;
  std::uint32_t fault_axis_error_ = 0;
  std::uint8_t last_reported_state_ = 0;

  double state_entered_s_ = 0.0;
  double next_request_s_ = 0.0;
  bool request_sent_ = false;     // this bring-up's request has gone out at least once
  double request_sent_s_ = 0.0;   // ... first at this time: only later heartbeats confirm it
  double last_heartbeat_s_ = 0.0;
  std::uint32_t last_heartbeat_error_ = 0;

  // One-shot frames waiting for room in an outbox.
  bool pending_estop_ = false;
  bool pending_clear_errors_ = false;

  // The stop sequence: stop() asked for it (off stays stopped until start); due at the next
  // poll (a new unhealthy state or a stop() request), else after stop_resend_period_s.
  bool stop_requested_ = false;
  bool stop_due_ = false;
  double last_stop_s_ = 0.0;

  // The watchdog step of this bring-up: only answers read after its first requests went out
  // count.
  bool watchdog_sent_ = false;
  double next_watchdog_request_s_ = 0.0;
  bool watchdog_timeout_confirmed_ = false;
  bool watchdog_enable_confirmed_ = false;

  // Automatic recovery: the times of the last recoveries (a ring of recovery_max_attempts).
  std::array<double, kMaxRecoveryAttempts> recovery_times_s_{};
  std::uint32_t recovery_history_ = 0;  // recoveries recorded (the ring holds the newest)
  bool recovery_scheduled_ = false;
  double next_recovery_s_ = 0.0;
  bool recovery_exhausted_ = false;

  double setpoint_revps_ = 0.0;
  double setpoint_nm_ = 0.0;
  // Torque mode while running: hold_still() asked for the velocity-loop hold, and whether the
  // drive was last told velocity control (a mode frame the outbox refused is retried).
  bool hold_requested_ = false;
  bool drive_holding_ = false;
  // Torque mode's brake phase of the stop sequence, begun at brake_started_s_.
  bool braking_ = false;
  double brake_started_s_ = 0.0;
  FrameRateWindows heartbeat_windows_{};
  FrameRateWindows encoder_windows_{};
  std::uint32_t heartbeat_conflict_limit_ = 0;  // node_conflict_limit of the configuration
  std::uint32_t encoder_conflict_limit_ = 0;
  AxisFeedback feedback_{};
  TorqueFeedback torque_feedback_{};
  AxisCounters counters_{};
};

}  // namespace dfcov::drive
