#pragma once
// One emulated ODrive 0.6 axis as it answers over CAN Simple (SYSTEM.md, "Motor drivers over
// CAN"): it acts on the commands addressed to its node id and transmits a heartbeat and the
// encoder estimates periodically, whatever its state. Pure logic: no sockets, no clock — the
// caller passes simulated time in and hands a FrameSink to take the transmitted frames.
//
// Time. The first call carrying a time (on_frame, advance or inject) is the power-up instant;
// the first heartbeat and encoder frames are due one period later, then every period
// (computed as origin + k·period, so there is no drift). Every call first brings the axis to
// its time, processing in time order everything due on the way (periodic frames, a watchdog
// expiry), so a frame acts exactly at its own now_s whatever the caller's step. Frames due
// while catching up inside on_frame/inject wait in a small fixed queue (kPendingCapacity; the
// excess is counted in frames_dropped) and go out in order at the next advance(). A time
// earlier than the axis's clock (a receive timestamp a little behind) acts at the clock.
//
// Behaviour, where ODrive's has to be chosen:
//  - power-up state is idle (1) with no control mode; Set_Controller_Mode stores any modes.
//  - Set_Axis_State(8) enters closed loop only with axis_error == 0 and control mode velocity
//    (2) with input mode passthrough (1) or velocity ramp (2), or control mode torque (1) with
//    passthrough; velocity ramp follows the same motor model, whose acceleration limit is the
//    ramp. Any other mode raises BAD_CONFIG (0x10) and the axis stays idle. With an error
//    already set the request is refused and nothing changes. Requests of other states
//    (calibration, ...) are refused. Refusals count requests_refused.
//  - The control mode picks the mechanics: velocity control the first-order velocity loop of
//    MotorModel; torque control the rotor of TorqueMotorModel (inertia with the reflected load,
//    viscous and Coulomb friction, torque constant, torque limit). A change of mode hands the
//    rotor's position and velocity from one model to the other. Whichever runs, idle applies
//    nothing: the velocity model decays to 0, the torque model coasts against its friction.
//  - Set_Input_Vel stores the velocity set-point and, as ODrive's passthrough does, its torque
//    feed-forward as the torque input; Set_Input_Torque stores the torque input. They drive the
//    motor only in closed loop (velocity mode ignores the torque input). Every transition to
//    idle zeroes both.
//  - Get_Iq and Get_Torques go out every iq_period_s / torques_period_s when those are > 0
//    (ODrive's iq_msg_rate_ms and torques_msg_rate_ms; 0, off, is its factory setting): in
//    torque control the model's Iq = τ/K_t and torques; in velocity control the torque the
//    velocity loop accelerates the rotor with; 0 in idle.
//  - The watchdog powers up as ODrive's factory configuration has it: off (enable_watchdog
//    false, watchdog_timeout 0). Endpoint writes (RxSdo 0x004) to watchdog_timeout_endpoint
//    (float, ≥ 0) and enable_watchdog_endpoint (bool) change it; reads of either are answered
//    with TxSdo 0x005 carrying the value held. Other endpoints and invalid values are refused
//    (counted, no answer). Every well-formed command addressed to the axis, endpoint access
//    included, feeds the watchdog; once enabled, in closed loop, watchdog_timeout without one
//    raises WATCHDOG_TIMER_EXPIRED and goes idle (the trip happens at exactly last_frame +
//    timeout, inside whatever step spans it; a timeout of 0 trips at the first instant with no
//    frame, as the real drive's zero tolerance does).
//  - Estop raises ESTOP_REQUESTED and goes idle. Clear_Errors zeroes axis_error, state stays.
//  - Malformed frames (wrong length, unknown command, NaN) and frames only a drive sends
//    (heartbeat, encoder estimates, TxSdo) are counted in frames_rejected and never acted on;
//    they do not feed the watchdog.
#include <cstdint>

#include "dfcov/common/can/odrive_can_simple.hpp"
#include "dfcov/common/status.hpp"
#include "dfcov/drive/odrive_sdo.hpp"
#include "drives/axis_errors.hpp"
#include "drives/drive_fault.hpp"
#include "drives/frame_sink.hpp"
#include "drives/motor_model.hpp"
#include "drives/torque_motor_model.hpp"

namespace dfcov::sim {

struct EmulatedAxisConfig {
  std::uint8_t node_id = 0;          // 0..63
  double heartbeat_period_s = 0.1;   // ≥ 1e-4
  double encoder_period_s = 0.01;    // ≥ 1e-4
  // The watchdog's power-up (saved) configuration; the default is the factory one: off.
  bool watchdog_enabled = false;
  double watchdog_timeout_s = 0.0;  // ≥ 0; +infinity never trips
  // Cyclic readbacks; 0 sends none (ODrive's factory setting), else ≥ 1e-4.
  double iq_period_s = 0.0;
  double torques_period_s = 0.0;
  // The endpoint table of the firmware release emulated (odrive_sdo.hpp).
  std::uint16_t watchdog_timeout_endpoint = drive::kEndpointWatchdogTimeout;
  std::uint16_t enable_watchdog_endpoint = drive::kEndpointEnableWatchdog;
  // DriveFault::flood: one frame every flood_period_s (≥ 1e-5), with id flood_can_id (0..0x7FF;
  // -1: the axis's own heartbeat id) and its heartbeat's payload.
  double flood_period_s = 0.00025;
  std::int32_t flood_can_id = -1;
  MotorParams motor{};
  TorqueMotorParams torque_motor{};
};

Status validate(const EmulatedAxisConfig& config);

struct AxisCounters {
  std::uint64_t frames_received = 0;       // addressed to this node while it could hear
  std::uint64_t frames_rejected = 0;       // of those, malformed or not a command
  std::uint64_t frames_unheard = 0;        // addressed to it while silent
  std::uint64_t requests_refused = 0;      // state requests and endpoint accesses it did not carry out
  std::uint64_t endpoint_writes = 0;       // accepted RxSdo writes
  std::uint64_t endpoint_reads = 0;        // RxSdo reads answered
  std::uint64_t watchdog_trips = 0;
  std::uint64_t heartbeats_sent = 0;       // corrupt ones included
  std::uint64_t encoder_frames_sent = 0;   // corrupt ones included
  std::uint64_t readback_frames_sent = 0;  // Get_Iq and Get_Torques, corrupt ones included
  std::uint64_t corrupt_frames_sent = 0;
  std::uint64_t flood_frames_sent = 0;     // DriveFault::flood
  std::uint64_t frames_dropped = 0;        // pending queue overflow (see "Time" above)
};

class EmulatedAxis {
 public:
  static constexpr std::size_t kPendingCapacity = 32;

  // Power-up: idle, no error, no fault, motor at rest at 0, counters zeroed, clock unset.
  Status configure(const EmulatedAxisConfig& config);

  // True when the frame carries this axis's node id (standard 11-bit ids only).
  bool addresses(const can::Frame& frame) const;

  // ok when acted on (or unheard while silent); unknown_id for another node's frame (not
  // counted); invalid_argument / not_finite for a malformed frame (counted, not acted on).
  Status on_frame(const can::Frame& frame, double now_s);

  // Brings the axis to now_s and sends every frame due up to it, in time order.
  // invalid_argument when now_s is behind the clock (nothing advances; queued frames still go).
  Status advance(double now_s, FrameSink& sink);

  // Faults take effect at now_s (see drive_fault.hpp); DriveFault::none clears.
  Status inject(DriveFault fault, double now_s);
  // Ends the injected fault at the axis's current time. A latched DRV_FAULT stays until
  // Clear_Errors.
  void clear_fault() { fault_ = DriveFault::none; }

  std::uint8_t node_id() const { return config_.node_id; }
  bool configured() const { return configured_; }
  double clock_s() const { return clock_s_; }
  double velocity_revps() const;
  double position_rev() const;
  double target_revps() const { return motor_.target_revps(); }
  std::uint32_t axis_state() const { return axis_state_; }
  std::uint32_t axis_error() const { return axis_error_; }
  std::uint32_t control_mode() const { return control_mode_; }
  std::uint32_t input_mode() const { return input_mode_; }
  double input_velocity_revps() const { return input_velocity_revps_; }
  double input_torque_nm() const { return input_torque_nm_; }
  // The torque the motor applies now (the torque model's in torque control).
  double applied_torque_nm() const;
  // The rotor's motion imposed from outside, for a plant that integrates the body the wheel
  // drives (host_sim/processes/robot_plant.cpp, torque mode): both mechanical models take it, so
  // the encoder reports it and a change of control mode continues from it. Non-finite values
  // are ignored.
  void set_motion(double position_rev, double velocity_revps);
  const TorqueMotorModel& torque_motor() const { return torque_motor_; }
  DriveFault fault() const { return fault_; }
  // The id its flood is sent with (DriveFault::flood).
  std::uint32_t flood_id() const;
  bool watchdog_enabled() const { return watchdog_enabled_; }
  double watchdog_timeout_s() const { return watchdog_timeout_s_; }
  AxisCounters counters() const;

 private:
  Status catch_up(double now_s, FrameSink& sink, double& at_s);
  void run_until(double t_s, FrameSink& sink);
  void apply(const can::Message& message);
  void apply_endpoint(const drive::SdoMessage& message, double at_s);
  void request_state(std::uint32_t requested_state);
  bool mode_supported() const;
  void go_idle();
  bool torque_controlled() const { return control_mode_ == can::kControlModeTorque; }
  void set_control_mode(std::uint32_t control_mode, std::uint32_t input_mode);
  void apply_inputs();
  void step_mechanics(double dt_s);
  void emit_readback(FrameSink& sink, double at_s, can::CommandId command);
  void emit_heartbeat(FrameSink& sink, double at_s);
  void emit_encoder(FrameSink& sink, double at_s);
  void emit_flood(FrameSink& sink, double at_s);

  EmulatedAxisConfig config_{};
  bool configured_ = false;
  MotorModel motor_{};
  TorqueMotorModel torque_motor_{};
  std::uint32_t axis_state_ = can::kAxisStateIdle;
  std::uint32_t axis_error_ = 0;
  std::uint32_t control_mode_ = 0;
  std::uint32_t input_mode_ = 0;
  double input_velocity_revps_ = 0.0;
  double input_torque_nm_ = 0.0;
  DriveFault fault_ = DriveFault::none;
  bool watchdog_enabled_ = false;
  double watchdog_timeout_s_ = 0.0;

  bool started_ = false;
  double origin_s_ = 0.0;
  double clock_s_ = 0.0;
  double last_command_s_ = 0.0;
  std::uint64_t heartbeats_due_ = 0;  // periods elapsed since power-up, sent or not
  std::uint64_t encoders_due_ = 0;
  std::uint64_t iq_due_ = 0;
  std::uint64_t torques_due_ = 0;
  // DriveFault::flood: frame k of the flood is due at flood_origin_s_ + k·flood_period_s.
  double flood_origin_s_ = 0.0;
  std::uint64_t flood_sent_ = 0;
  FrameBuffer<kPendingCapacity> pending_{};
  AxisCounters counters_{};
};

}  // namespace dfcov::sim
