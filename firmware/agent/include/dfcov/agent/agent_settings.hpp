#pragma once
// Everything the agent file (docs/processes.md) says, as plain fixed-size values: the loader
// fills it, AgentLoop runs from it. Gains, task and grid are not here: they come with the Mission.
#include <array>
#include <cstdint>

#include "dfcov/common/fixed_vector.hpp"
#include "dfcov/common/geometry.hpp"
#include "dfcov/controller/agent_controller.hpp"
#include "dfcov/drive/axis_config.hpp"
#include "dfcov/drive/base_kinematics.hpp"
#include "dfcov/runtime/realtime_settings.hpp"

namespace dfcov::agent {

enum class ClockKind : std::uint8_t {
  lockstep = 0,   // one tick per SimClock step, time = the simulator's t_k
  monotonic = 1,  // own periodic timer, time = latest SimClock + its age
};

// Where the loop's time comes from (docs/time-base.md, "Two time bases").
enum class TimeBase : std::uint8_t {
  simulator = 0,  // the simulator's SimClock of our run (lockstep: its steps; monotonic: its epoch)
  wall = 1,       // monotonic clock only: the synchronised wall clock, CLOCK_REALTIME from kEpochUnixS
};
// What a wall-clock robot does when its clock cannot be trusted.
enum class ClockCheck : std::uint8_t {
  require = 0,  // hold still while the kernel says unsynchronised, or its error bound exceeds the limit
  off = 1,      // robots that share one host, and so one clock (tests, a bench)
};

// A clock worse than this is not a synchronised clock (and would age every pose by 2 s).
inline constexpr double kMaxClockError_s = 1.0;

struct TimeBaseSettings {
  TimeBase base = TimeBase::simulator;
  ClockCheck check = ClockCheck::require;
  // The largest error each robot's clock may have. The guard ages every neighbour's pose by
  // twice this (both clocks may be off, in opposite directions), so it is also a cost: at
  // 1 m/s, 10 ms is 2 cm more clearance.
  double max_clock_error_s = 0.01;
  // Simulator time base: the SimClock.run_id of the run this agent belongs to (dfsim writes it).
  std::uint64_t run_id = 0;
};

enum class BaseKindSetting : std::uint8_t { differential = 0, mecanum = 1 };

// IFNAMSIZ is 16; a little more keeps a too-long name visible to the error message.
inline constexpr std::size_t kInterfaceNameCapacity = 32;

struct CanSettings {
  std::array<char, kInterfaceNameCapacity> interface_name{};  // "" = ideal actuation, no drives
  BaseKindSetting base = BaseKindSetting::differential;
  FixedVector<std::uint8_t, 4> nodes{};
  double wheel_radius_m = 0.05;
  double track_width_m = 0.30;
  double half_wheelbase_m = 0.15;
  double half_track_m = 0.15;
  double max_wheel_revps = 20.0;
  double heartbeat_timeout_s = 0.35;
  // The rates the drives are configured to send at (drive::set_send_periods): the node-conflict
  // rule and the encoder timeouts are built on them.
  double heartbeat_period_s = drive::AxisConfig{}.heartbeat_period_s;
  double encoder_period_s = drive::AxisConfig{}.encoder_period_s;
  // The drives' own watchdog and the recovery from faults (docs/motor-drives.md); the defaults
  // are drive::AxisConfig's.
  drive::WatchdogPolicy watchdog = drive::AxisConfig{}.watchdog_policy;
  double drive_watchdog_timeout_s = drive::AxisConfig{}.drive_watchdog_timeout_s;
  std::uint16_t watchdog_timeout_endpoint = drive::AxisConfig{}.watchdog_timeout_endpoint;
  std::uint16_t enable_watchdog_endpoint = drive::AxisConfig{}.enable_watchdog_endpoint;
  std::uint32_t recovery_max_attempts = drive::AxisConfig{}.recovery_max_attempts;
  // Torque mode (docs/agent.md, "Robots with mass"): a robot with drift commands wheel torques,
  // each limited to max_wheel_torque_nm (required, no default: as max_wheel_revps, it is the
  // drive's and the wheel's, not the controller's). A first-order robot stays in velocity mode.
  drive::ControlMode control_mode = drive::ControlMode::velocity;
  double max_wheel_torque_nm = 0.0;

  bool ideal() const { return interface_name[0] == '\0'; }
};

// A tick's tiles leave in one I/O round of the DDS link, so they must fit its tile outbox
// (dds::MessageTraits<dfcov_msg_CoverageTile>::kOutboxDepth; asserted in agent_loop.cpp).
inline constexpr std::int32_t kMaxTilesPerTick = 16;
// comms.wait_for_neighbours: every one waited for must fit in the neighbour table.
inline constexpr std::uint16_t kMaxWaitForNeighbours = static_cast<std::uint16_t>(ctrl::kMaxNeighbours);

struct CommsSettings {
  double range_m = 0.0;              // R_com; 0 = unlimited
  double neighbour_timeout_s = 1.0;  // not heard for this long: no longer covering
  std::int32_t tiles_per_tick = 1;  // ≤ kMaxTilesPerTick
  // The agent does not move until it has heard this many other agents' descriptors (the rest
  // of its team): a body never heard from is one the safety guard cannot see, and discovery
  // over a lossy radio can leave two robots strangers for seconds (docs/agent.md, "Waiting for
  // the team"). 0: no wait. At most kMaxWaitForNeighbours.
  std::uint16_t wait_for_neighbours = 0;
};

// Monotonic clock: what the loop does when its ticks come late (docs/agent.md, "Overruns"). A
// late tick leaves the last command on for longer than the period the safety guard assumed, so
// after `hold_after_ticks` control ticks in a row that followed an overrun the robot is held
// still, until `release_after_ticks` ticks in a row have come on time.
struct OverrunPolicy {
  std::int32_t hold_after_ticks = 3;      // 0: never hold (only the fault bit)
  std::int32_t release_after_ticks = 20;  // ≥ 1
};
inline constexpr std::int32_t kMaxOverrunTicks = 10000;

struct AgentSettings {
  std::uint16_t agent_id = 0;
  ClockKind clock = ClockKind::lockstep;
  double period_s = 0.05;
  TimeBaseSettings time{};
  // Memory locking, SCHED_FIFO priority and CPU of the loop ([loop] lock_memory, priority, cpu).
  runtime::RealtimeSettings realtime{};
  OverrunPolicy overrun{};
  std::uint32_t domain_id = 0;
  CanSettings can{};
  // id, period, adf, dynamics, steering, limits, radii, guard share, switching; gains stay at
  // their defaults until a Mission brings them.
  ctrl::AgentConfig robot{};
  Pose start{};
  CommsSettings comms{};
};

// Checks the values the controller and the base do not check themselves (period, comms,
// nodes against the base kind) and then ctrl::validate(robot).
Status validate(const AgentSettings& settings);

// The base kind a dynamics runs on: differential for the unicycles, mecanum for the rest.
BaseKindSetting base_kind_for(ctrl::DynamicsKind dynamics);
// A robot with drift commands torques; a first-order one velocities.
drive::ControlMode control_mode_for(ctrl::DynamicsKind dynamics);

// What the drive layer is configured with for these settings: the base's geometry, and the
// drive of wheel `wheel` (< can.nodes.size()). The one mapping from the settings to the drives,
// for dfagent and dfbase.
drive::BaseGeometry geometry_of(const CanSettings& can);
drive::AxisConfig axis_config_of(const CanSettings& can, std::size_t wheel);

}  // namespace dfcov::agent
