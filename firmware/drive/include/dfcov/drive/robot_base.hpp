#pragma once
// The robot's wheels as one object: up to four AxisDrivers, the base geometry and the wheel
// odometry. The control loop commands a velocity, polls once per period and sends the outbox;
// the bus hands every received frame to on_frame.
//
// Safety rule: wheel set-points go out only while EVERY axis is running. If any axis is
// bringing up, faulted, estopped or off, every running axis is sent 0 (one live wheel alone
// would spin the robot), and health() names the first such axis and why. The axes that are not
// healthy are themselves sent the stop sequence (zero, then idle; see axis_driver.hpp).
//
// Recovery: a faulted axis is cleared and brought up again on its own, within the bounds of its
// AxisConfig (recovery_*), except after a node conflict (a configuration error, held until
// clear_errors_and_restart); the base's command stays dropped, so the robot moves again only on a
// fresh command once every axis runs.
//
// Command timeout: a command holds for command_timeout_s. A command counts as given at the
// first poll after it (the command calls take no time); a poll that finds the standing command
// older than the timeout commands zero to every axis until the next command.
//
// Torque mode (every axis configured ControlMode::torque; one base cannot mix modes): the base
// takes body wrenches (command_body_wrench, command_world_wrench) instead of velocities, maps
// them to wheel torques (wheel_torques_from_body_wrench) and scales all wheels by one factor to
// keep within every max_torque_nm. "Zero" in the rules above — no command yet, a timed-out
// command, an axis not running — is not zero torque, which would let the robot roll on, but
// AxisDriver::hold_still(): each running wheel actively held at zero speed by its drive. A
// commanded zero wrench is zero torque.
#include <array>
#include <cstddef>
#include <cstdint>

#include "dfcov/common/can/odrive_can_simple.hpp"
#include "dfcov/common/geometry.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/common/status.hpp"
#include "dfcov/drive/axis_driver.hpp"
#include "dfcov/drive/base_kinematics.hpp"
#include "dfcov/drive/frame_outbox.hpp"
#include "dfcov/drive/odrive_sdo.hpp"
#include "dfcov/drive/wheel_odometry.hpp"

namespace dfcov::drive {

inline constexpr std::size_t kMaxAxes = kMaxWheels;

struct BaseSafety {
  // No new body command for longer than this: every axis is commanded 0. Five periods of the
  // agent's default 0.05 s tick; must exceed the period at which the caller commands.
  double command_timeout_s = 0.25;
};

// ok, or not_finite / invalid_argument (a timeout ≤ 0).
Status validate(const BaseSafety& safety);

struct BaseHealth {
  bool ok = false;              // every axis running
  std::uint8_t node_id = 0;     // the first axis (in wheel order) that is not running ...
  AxisState state = AxisState::off;
  FaultReason reason = FaultReason::none;  // ... why, if it is faulted
  std::uint32_t axis_error = 0;            // ... and the drive's error bits
  std::size_t faulted_axes = 0;            // faulted or estopped
  bool command_timed_out = false;          // the last command is older than command_timeout_s
  bool recovery_exhausted = false;         // an axis stays faulted: its recovery budget is spent
};

struct BaseCounters {
  std::uint32_t frames = 0;          // frames handed to on_frame
  std::uint32_t malformed = 0;       // frames the codec refused (length, command, NaN, id)
  std::uint32_t unknown_node = 0;    // well-formed frames of nodes this base does not own
  std::uint32_t odometry_updates = 0;
  std::uint32_t saturated_commands = 0;  // commands scaled down to the wheel limits
  std::uint32_t command_timeouts = 0;    // commands that timed out (each counted once)
};

class RobotBase {
 public:
  // Axis i drives wheel i (see base_kinematics.hpp for the order); the number of axes must
  // equal the base's wheel count and node ids must be distinct.
  Status configure(const BaseGeometry& geometry, Span<const AxisConfig> axes,
                   const BaseSafety& safety = BaseSafety{});
  bool configured() const { return configured_; }

  Status start(double now_s);
  // Every axis, faulted or not, gets the stop sequence (zero, then idle).
  Status stop(double now_s);
  Status estop(double now_s);
  // Faulted, estopped and off axes are cleared and brought up again; running ones stay.
  Status clear_errors_and_restart(double now_s);

  // Decodes and routes (endpoint answers, TxSdo, included). Codec errors are counted and
  // returned; frames of other nodes are counted and answered with unknown_id.
  Status on_frame(const can::Frame& frame, double rx_time_s);

  // Commands hold until the next command or command_timeout_s. A differential base takes (v, ω) and a body
  // velocity without sideways part; command_world_velocity needs a holonomic (mecanum) base.
  Status command_unicycle(double v_mps, double omega_radps);
  Status command_body_velocity(double vx_mps, double vy_mps, double omega_radps);
  // World frame (the controller's single-integrator command), rotated into the body by the
  // odometry heading.
  Status command_world_velocity(double vx_mps, double vy_mps, double omega_radps);
  // Torque mode: a force [N] and torque [N·m] on the body. A differential base takes no
  // sideways force (fy_n ≠ 0 is invalid_argument); command_world_wrench needs a mecanum base and
  // is rotated into the body by the odometry heading. A velocity base refuses these, and a
  // torque base the velocity commands (invalid_argument); a refused command drops the standing
  // one.
  Status command_body_wrench(double fx_n, double fy_n, double tau_nm);
  Status command_world_wrench(double fx_n, double fy_n, double tau_nm);
  // Drops the standing command: every running wheel is then held at rest (velocity mode: zero
  // speed; torque mode: the drives' velocity loops at zero speed) until the next command.
  void hold_still() { drop_command(); }
  bool torque_mode() const { return torque_mode_; }
  // Factor ≤ 1 the last accepted command was scaled by to respect the wheel limits.
  double last_command_scale() const { return command_scale_; }

  // Applies the timeouts, decides the set-points (see the safety rule above) and queues every
  // axis's frames. The first failure is returned; every axis is still polled.
  Status poll(double now_s, FrameOutbox& outbox);

  BaseHealth health() const;
  const Pose& odometry() const { return odometry_.pose(); }
  Status reset_odometry(const Pose& pose) { return odometry_.reset(pose); }

  // The node ids this base owns, in wheel order (for the bus's kernel filters).
  Span<const std::uint8_t> node_ids() const { return Span<const std::uint8_t>(node_ids_.data(), axis_count_); }
  std::size_t axis_count() const { return axis_count_; }
  const AxisDriver& axis(std::size_t i) const { return axes_[i]; }
  const BaseGeometry& geometry() const { return geometry_; }
  const BaseSafety& safety() const { return safety_; }
  // Axis set-points [rev/s, mounting signs applied] that the last command asked for.
  const WheelValues& commanded_axis_revps() const { return command_axis_revps_; }
  // Torque mode: axis torques [N·m, mounting signs applied] of the last command.
  const WheelValues& commanded_axis_nm() const { return command_axis_nm_; }
  const BaseCounters& counters() const { return counters_; }

 private:
  Status command_wheels(const WheelValues& wheels_revps);
  Status command_wheel_torques(const WheelValues& wheels_nm);
  void drop_command();
  Status set_axis_setpoints();
  void update_odometry();
  bool all_running() const;

  BaseGeometry geometry_{};
  BaseSafety safety_{};
  bool configured_ = false;
  std::size_t axis_count_ = 0;
  std::array<AxisDriver, kMaxAxes> axes_{};
  std::array<std::uint8_t, kMaxAxes> node_ids_{};
  std::array<std::uint32_t, kMaxAxes> odometry_sequence_{};  // encoder reading last integrated
  bool torque_mode_ = false;
  WheelValues command_axis_revps_{};
  WheelValues command_axis_nm_{};
  bool torque_command_ = false;  // a wrench command stands (else the wheels are held still)
  double command_scale_ = 1.0;
  // The command timeout: a command given since the last poll is stamped by the next one.
  bool command_unstamped_ = false;
  bool command_stamped_ = false;
  bool command_timed_out_ = false;
  double command_stamp_s_ = 0.0;
  WheelOdometry odometry_{};
  BaseCounters counters_{};
};

}  // namespace dfcov::drive
