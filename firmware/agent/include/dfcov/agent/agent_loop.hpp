#pragma once
// One robot's loop: DDS in, CAN in, the controller's tick, CAN out, DDS out (docs/agent.md).
// main() drives it; the tests drive the same object. setup() is the set-up phase (it may
// allocate: the DDS participant, the bus); every other call is the run phase and never
// touches the heap (tests/agent/test_agent_loop_allocation.cpp).
//
// The object is large (the controller ~1.6 MB, the DDS link ~0.5 MB, a raster buffer):
// give it static storage, or allocate it before the run phase.
#include <cstdint>
#include <limits>

#include "dfcov/agent/agent_settings.hpp"
#include "dfcov/agent/connectivity_conversions.hpp"
#include "dfcov/agent/conversions.hpp"
#include "dfcov/agent/input_verdict.hpp"
#include "dfcov/agent/mission_decoder.hpp"
#include "dfcov/agent/neighbour_table.hpp"
#include "dfcov/agent/raster_assembler.hpp"
#include "dfcov/agent/round_holdback.hpp"
#include "dfcov/agent/scan_conversions.hpp"
#include "dfcov/can_bus/drive_bus_link.hpp"
#include "dfcov/controller/agent_controller.hpp"
#include "dfcov/dds/dds_link.hpp"
#include "dfcov/drive/robot_base.hpp"

namespace dfcov::agent {

struct LoopCounters {
  std::uint64_t ticks = 0;
  std::uint64_t last_step = 0;            // lockstep: the last SimClock step ticked
  // SimClocks not taken: not the next step (lockstep), not finite, of another run, far from our
  // own count (monotonic), or any at all on the wall time base.
  std::uint64_t clock_ignored = 0;
  std::uint64_t missions_applied = 0;
  std::uint64_t missions_rejected = 0;
  std::uint64_t density_tiles_rejected = 0;
  std::uint64_t mocap_fixes = 0;          // ticks whose pose was a motion-capture fix
  std::uint64_t odometry_ticks = 0;       // ticks whose pose came from odometry
  std::uint64_t controller_errors = 0;
  std::uint64_t publish_failures = 0;
  std::uint64_t can_transmit_failures = 0;
  std::uint64_t loop_overruns = 0;        // monotonic: from the periodic timer
  std::uint64_t base_unhealthy_ticks = 0;
  std::uint64_t consensus_rounds = 0;        // λ2 estimator rounds run (R per control period)
  std::uint64_t consensus_round_errors = 0;  // rounds the estimator refused (it restarts itself)
  std::uint64_t consensus_states_held = 0;   // neighbours' states that arrived a round early
  std::uint64_t consensus_states_dropped = 0;  // early states dropped: more senders than fit
  // States handed over a round or more after the one they were meant for: in lockstep, a
  // neighbour's state that reached us after the simulator's clock of the next round (the two
  // travel different paths, docs/processes.md); in monotonic mode, timers that drift apart.
  std::uint64_t consensus_states_late = 0;
  std::uint64_t scans_used = 0;           // proximity scans the controller took in
  std::uint64_t estop_ticks = 0;          // ticks spent stopped by an operator's EStop
  // Robots with mass: ticks held still because a wheel's speed was not fresh, and wrench
  // commands the base refused.
  std::uint64_t velocity_unknown_ticks = 0;
  std::uint64_t wrench_refusals = 0;
  std::uint64_t team_wait_ticks = 0;  // monotonic: ticks held still until the team was heard
  std::uint64_t overrun_hold_ticks = 0;  // monotonic: ticks held still by the overrun policy
  std::uint64_t clock_untrusted_ticks = 0;  // wall time base: ticks held still, clock not trusted
  std::uint64_t missions_ahead = 0;  // Missions refused: id too far ahead of our clock (kMissionIdLeadS)
};

// The period of dfagent's timer in monotonic mode: the control period divided into its
// consensus rounds (one tick_monotonic() call each).
double monotonic_timer_period_s(const AgentSettings& settings);

class AgentLoop {
 public:
  // Starts the DdsLink with the agent's topics, opens the bus and configures the base when
  // can.interface is not "". invalid_argument: bad settings; not_configured: DDS or the bus
  // could not be opened (see dds_error() / the bus's errno).
  Status setup(const AgentSettings& settings);

  // Lockstep, called in a polling loop. Before joining it waits for a mission (and its raster)
  // and then publishes AgentDescriptor and StepDone{0}; after, it runs one tick per new SimClock
  // step, and one consensus round per later round of the same step (SimClock.round ≥ 1,
  // connectivity only). True when it ticked.
  bool poll_lockstep();
  // poll_lockstep(), and when it did not tick, sleeps until the link delivers a clock or a
  // mission, or kLockstepWait_ns passes (so a stop request and the "ready" repeats get
  // through). What dfagent's lockstep loop calls; true when it ticked.
  static constexpr std::int64_t kLockstepWait_ns = 100'000'000;
  bool serve_lockstep();
  bool joined() const { return joined_; }
  // comms.wait_for_neighbours: whether that many others have been heard (latched: a member that falls
  // silent later is the guard's business, not a reason to stop), and how many are known now.
  bool team_heard() const { return team_heard_; }
  std::size_t neighbours_known() const { return table_.known(); }

  // Monotonic, called once per timer period (monotonic_timer_period_s) at monotonic time now_s;
  // `overruns` is the timer's count so far. Every consensus_rounds()-th call is a control tick
  // (which runs round 0), the calls between run the period's other rounds.
  void tick_monotonic(double now_s, std::uint64_t overruns);
  // How long the call that just returned took (its caller's clock, from the wake-up): the worst
  // goes out in AgentStatus.worst_cycle_us.
  void note_cycle_ns(std::int64_t cycle_ns);
  // Wall time base: what the kernel says of the clock (dfagent asks it about once a second).
  // Unsynchronised, or an error bound above time.max_clock_error_s, holds the robot still
  // (clock_check = "require"); the bound goes out in AgentStatus.clock_error_us.
  void note_clock_sync(bool synchronised, double max_error_s);
  bool clock_trusted() const { return clock_trusted_; }
  // Monotonic, simulator time base: a SimClock this far from our own count is ignored.
  static constexpr double kClockJump_s = 1.0;
  // Monotonic, simulator time base, in a dfsim run (time.run_id set): before the run's first
  // SimClock our own count starts this far below 0, so that the run's clock, which starts at 0
  // once every agent has joined, moves our time forward (docs/time-base.md).
  static constexpr double kPreClockLead_s = 1000.0;
  std::int64_t worst_cycle_ns() const { return worst_cycle_ns_; }

  // Orderly stop frames for the drives (when there is a base), then the DDS link. Idempotent.
  void shutdown();

  const AgentSettings& settings() const { return settings_; }
  const LoopCounters& counters() const { return counters_; }
  const VerdictCounters& verdicts() const { return verdicts_; }
  const Pose& pose() const { return pose_; }
  // Robots with mass: the world-frame velocity the last tick gave the controller.
  const ctrl::Velocity& velocity() const { return velocity_; }
  ctrl::Mode mode() const { return mode_; }
  // The controller's λ̂2 after its last round; NaN without connectivity or a mission.
  double lambda2_estimate() const;
  std::uint32_t faults() const { return faults_; }
  bool has_mission() const { return has_mission_; }
  std::uint32_t mission_id() const { return current_mission_id_; }
  dds::DdsLink& link() { return link_; }
  const dds::DdsLink& link() const { return link_; }
  const can_bus::DriveBusLink* bus() const { return settings_.can.ideal() ? nullptr : &bus_; }
  // The robot's base (configured only with drives): each axis's state and fault reason.
  const drive::RobotBase& base() const { return base_; }

 private:
  void tick(double t_s, std::uint64_t step, bool lockstep);
  // Missions with an id above the current one, and not more than kMissionIdLeadS ahead of now_s.
  void take_missions(double now_s);
  void take_density_tiles();
  bool apply_mission(const DecodedMission& mission);
  // Motion-capture fixes stamped up to latest_s (the time of the next tick); later ones are
  // refused as from the future.
  void take_mocap(double latest_s);
  Pose sense_pose(double t_s);
  // Robots with mass: the velocity at the tick's pose; false when it is not known.
  bool sense_velocity(double t_s);
  void take_neighbours(double now_s);
  void take_coverage(double now_s);
  void take_scans(double now_s);
  // The operator's EStops for this robot or for every robot (latched until released).
  void take_estops();
  bool estopped() const { return estop_own_ || estop_every_; }
  bool connectivity_on() const { return has_mission_ && settings_.robot.connectivity.enabled; }
  void take_connectivity(double round_time_s);
  void consensus_round(double round_time_s);
  void lockstep_round(const dfcov_msg_SimClock& clock);
  double monotonic_time_s(double now_s);
  // `hold`: a stop by rule (no mission, controller error, EStop, unknown velocity), which torque
  // mode carries out as the drives' hold, not as a zero wrench.
  void act(const ctrl::Command& command, double t_s, bool hold);
  void tell(double t_s, const ctrl::TickReport& report);
  void publish_claim_if_due(const dfcov_msg_WaypointClaim& claim, double t_s);
  void publish_status_if_due(const dfcov_msg_AgentStatus& status, double t_s);
  template <typename T>
  void publish(const T& message);
  bool update_team_heard();
  void update_overrun_hold(bool late);

  AgentSettings settings_{};
  bool set_up_ = false;
  bool joined_ = false;
  bool descriptor_announced_ = false;  // lockstep: our descriptor went out with the mission
  bool team_heard_ = false;
  std::int64_t worst_cycle_ns_ = 0;
  std::int32_t late_ticks_in_a_row_ = 0;    // monotonic control ticks after an overrun
  std::int32_t timely_ticks_in_a_row_ = 0;  // and on time
  bool overrun_hold_ = false;
  bool clock_trusted_ = true;
  std::uint32_t clock_error_us_ = 0;
  bool shut_down_ = false;
  std::uint64_t ready_polls_ = 0;  // polls since StepDone{0} without a SimClock

  dds::DdsLink link_{};
  drive::RobotBase base_{};
  can_bus::DriveBusLink bus_{};
  bool base_started_ = false;
  ctrl::AgentController controller_{};
  NeighbourTable table_{};
  RasterAssembler raster_{};

  DecodedMission pending_{};
  bool has_pending_ = false;
  bool has_mission_ = false;
  std::uint32_t current_mission_id_ = 0;
  bool time_varying_ = false;
  bool mission_fault_ = false;
  bool estop_own_ = false;      // the latest EStop for our id says engaged
  bool estop_every_ = false;    // the latest EStop for every robot says engaged
  bool base_estopped_ = false;  // the drives were told to e-stop and not restarted since

  RoundHoldback holdback_{};
  std::uint8_t last_round_ = 0;         // lockstep: the last SimClock round run of last_step
  std::uint64_t monotonic_calls_ = 0;   // monotonic: timer periods so far (R per control period)
  bool state_due_ = false;              // the tick's round ran: its state goes out with the tick

  Pose pose_{};
  Pose odometry_{};  // ideal actuation: the command integrated
  ctrl::Velocity velocity_{};           // robots with mass: world frame, of this tick
  ctrl::Velocity odometry_velocity_{};  // ideal actuation with mass: the command integrated
  Pose fix_{};
  double fix_time_s_ = 0.0;
  bool fix_fresh_ = false;
  ctrl::Mode mode_ = ctrl::Mode::stopped;
  std::uint32_t faults_ = 0;
  std::uint32_t tick_faults_ = 0;
  double last_t_s_ = 0.0;
  double last_descriptor_s_ = 0.0;  // when our descriptor last went out from a tick

  // Monotonic time base: the latest SimClock and when it was taken.
  bool has_clock_ = false;
  double clock_time_s_ = 0.0;
  double clock_arrival_s_ = 0.0;
  double first_now_s_ = -1.0;

  LoopCounters counters_{};
  VerdictCounters verdicts_{};

  // Message scratch: members, so a tick's stack holds none of the larger ones.
  dfcov_msg_Mission mission_msg_{};
  dfcov_msg_DensityTile density_msg_{};
  dfcov_msg_CoverageTile tile_msg_{};
  dfcov_msg_WaypointClaim last_claim_{};  // the last claim published
  bool claim_sent_ = false;
  dfcov_msg_AgentStatus last_status_{};  // the last status published (status_news.hpp)
  bool status_sent_ = false;
  ctrl::CoverageTile tile_{};
  dfcov_msg_ProximityScan scan_msg_{};
  ctrl::ProximityScan scan_{};
  double last_scan_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace dfcov::agent
