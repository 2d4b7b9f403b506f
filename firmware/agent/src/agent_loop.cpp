#include "dfcov/agent/agent_loop.hpp"

#include <algorithm>
#include <cmath>

#include "dfcov/agent/base_motion.hpp"
#include "dfcov/agent/consensus_rounds.hpp"
#include "dfcov/agent/drive_status.hpp"
#include "dfcov/agent/fault_bits.hpp"
#include "dfcov/agent/status_news.hpp"
#include "dfcov/controller/decide/motion_model.hpp"
#include "dfcov/controller/estimate/coverage_tile.hpp"
#include "dfcov/dds/resource_limits.hpp"
#include "dfcov/controller/task/task_spec.hpp"

namespace dfcov::agent {

static_assert(kMaxTilesPerTick <= static_cast<std::int32_t>(dds::MessageTraits<dfcov_msg_CoverageTile>::kOutboxDepth),
              "a tick's tiles must fit the link's tile outbox (they go out in one round)");
static_assert(ctrl::kMaxConsensusRounds <= 255, "SimClock.round is an octet");
// The readers' resource limits must hold a full team, and the tiles of its full maps.
static_assert(static_cast<std::int32_t>(ctrl::kMaxNeighbours) + 1 <= dds::kMaxAgentInstances,
              "a full team must fit the agent-keyed readers' instance limit");
static_assert((static_cast<std::int64_t>(ctrl::kMaxMapCells) / ctrl::kTileCells + 1) *
                      (static_cast<std::int64_t>(ctrl::kMaxNeighbours) + 1) <=
                  dds::kMaxCoverageTileInstances,
              "a full team's full maps must fit the CoverageTile reader's instance limit");

namespace {

// Polls between two re-sends of StepDone{0}: a StepDone written before the simulator's reader
// matched ours is lost (the topic is volatile), so "ready" is repeated until the first step.
// serve_lockstep() polls when a clock or mission arrives and otherwise every kLockstepWait_ns
// (0.1 s): while it waits for the first step, that is a repeat every ~0.4 s.
constexpr std::uint64_t kReadyRepeatPolls = 4;

// How often a ticking agent repeats its descriptor: often enough that a neighbour whose table
// was full of silent agents knows us within a second of one being forgotten; rare enough to
// cost nothing (one small reliable sample per second).
constexpr double kDescriptorRepeat_s = 1.0;

}  // namespace

Status AgentLoop::setup(const AgentSettings& settings) {
  if (set_up_) return Status::invalid_argument;
  Status s = validate(settings);
  if (!is_ok(s)) return s;
  settings_ = settings;
  TableParams params;
  params.own_id = settings.agent_id;
  params.period_s = settings.period_s;
  params.timeout_s = settings.comms.neighbour_timeout_s;
  params.forget_after_s = 10.0 * settings.comms.neighbour_timeout_s;
  params.range_m = settings.comms.range_m;
  // A body heard from before its descriptor: assumed twice as fast and agile as this agent
  // (the team's limits are not known yet), which the guards turn into a wider berth.
  params.stranger_limits.max_speed_mps = 2.0 * settings.robot.limits.max_speed_mps;
  params.stranger_limits.max_turn_radps = 2.0 * settings.robot.limits.max_turn_radps;
  if (settings.time.base == TimeBase::wall) params.clock_disagreement_s = 2.0 * settings.time.max_clock_error_s;
  s = table_.configure(params);
  if (!is_ok(s)) return s;
  // A wall clock is not trusted until dfagent has asked the kernel (note_clock_sync).
  const bool wall = settings.time.base == TimeBase::wall;
  clock_trusted_ = !wall || settings.time.check == ClockCheck::off;
  clock_error_us_ = wall ? dfcov_msg_kClockErrorUnknown : 0u;
  pose_ = settings.start;
  odometry_ = settings.start;

  if (!settings.can.ideal()) {
    drive::AxisConfig axes[4];
    for (std::size_t i = 0; i < settings.can.nodes.size(); ++i) axes[i] = axis_config_of(settings.can, i);
    s = base_.configure(geometry_of(settings.can), Span<const drive::AxisConfig>(axes, settings.can.nodes.size()));
    if (!is_ok(s)) return s;
    s = base_.reset_odometry(settings.start);
    if (!is_ok(s)) return s;
    s = bus_.open(settings.can.interface_name.data(), base_);
    if (!is_ok(s)) return Status::not_configured;
    // On the simulator's clock a frame's wall-clock age means nothing.
    bus_.use_receive_age(settings.clock == ClockKind::monotonic);
  }

  dds::LinkConfig link_config;
  link_config.agent_id = settings.agent_id;
  link_config.domain_id = settings.domain_id;
  link_config.publishes = dds::kAgentPublishes;
  link_config.subscribes = dds::kAgentSubscribes;
  link_config.own_sensor_data_only = true;
  // What a lockstep agent waits for: the next step, or (before it joins) its mission.
  link_config.wake_on = dds::topic_mask(dds::Topic::sim_clock, dds::Topic::mission, dds::Topic::density_tile);
  // Lockstep: the team's samples are taken in the round the clock wakes, as they would be had
  // each woken the I/O thread on arrival. On a timer the inputs stay as fresh as they come.
  if (settings.clock == ClockKind::lockstep) link_config.io_wakes_on = link_config.wake_on;
  s = link_.start(link_config);
  if (!is_ok(s)) return s;
  set_up_ = true;
  if (settings.clock == ClockKind::monotonic) publish(descriptor_msg(settings.robot));
  return Status::ok;
}

template <typename T>
void AgentLoop::publish(const T& message) {
  if (!is_ok(link_.publish(message))) {
    ++counters_.publish_failures;
    tick_faults_ |= kFaultDdsPublish;
  }
}

bool AgentLoop::poll_lockstep() {
  if (!set_up_ || shut_down_) return false;
  take_missions(last_t_s_ + settings_.period_s);
  // Before the clock is read the next tick can only be the next step's.
  take_mocap(last_t_s_ + settings_.period_s);
  if (!joined_) {
    if (!has_mission_) return false;
    if (!descriptor_announced_) {
      publish(descriptor_msg(settings_.robot));
      descriptor_announced_ = true;
    }
    // Not ready until the whole team is heard: the world's join waits for us (and its timeout
    // names us), so no step is run with a member invisible to our guard.
    take_neighbours(last_t_s_);
    if (!update_team_heard()) return false;
    dfcov_msg_StepDone ready{};
    ready.agent_id = settings_.agent_id;
    ready.step = 0;
    publish(ready);
    joined_ = true;
    ready_polls_ = 0;
    return false;
  }
  // Newer: a later step, or (connectivity) a later consensus round of the step ticked last.
  const std::int32_t rounds = consensus_rounds(settings_.robot.connectivity);
  // The world waits for every StepDone before the next step, so a step never skips: a clock
  // that jumps ahead (or whose time is not step · period) is not the world's, and taking it
  // would make every true clock after it look old and stop lockstep for good.
  // A clock of another run (an old simulator still up, a second one on the domain) is not ours.
  const double period_s = settings_.period_s;
  const std::uint64_t run_id = settings_.time.run_id;
  const auto newer = [rounds, period_s, run_id](const dfcov_msg_SimClock& c, std::uint64_t step, std::uint8_t round) {
    const double expected_s = static_cast<double>(c.step) * c.period_s;
    if (c.run_id != run_id || !(std::fabs(c.period_s - period_s) <= 1e-9 * period_s) ||
        !(std::fabs(c.time_s - expected_s) <= 1e-6 * (1.0 + expected_s))) {
      return false;
    }
    if (c.step != step) return c.step == step + 1;
    return step > 0 && c.round > round && c.round < rounds;
  };
  dfcov_msg_SimClock clock{};
  dfcov_msg_SimClock latest{};
  bool fresh = false;
  while (link_.take(clock)) {
    const bool is_newer = fresh ? newer(clock, latest.step, latest.round) : newer(clock, counters_.last_step, last_round_);
    if (is_newer && std::isfinite(clock.time_s)) {
      latest = clock;
      fresh = true;
    } else {
      ++counters_.clock_ignored;
    }
  }
  if (!fresh) {
    if (counters_.last_step == 0 && ++ready_polls_ % kReadyRepeatPolls == 0) {
      dfcov_msg_StepDone ready{};
      ready.agent_id = settings_.agent_id;
      publish(ready);
    }
    return false;
  }
  if (latest.step == counters_.last_step) {
    last_round_ = latest.round;
    lockstep_round(latest);
    return false;
  }
  counters_.last_step = latest.step;
  last_round_ = 0;
  // The step's MocapPose was delivered before its clock, possibly after the take above.
  take_mocap(latest.time_s);
  tick(latest.time_s, latest.step, true);
  return true;
}

bool AgentLoop::update_team_heard() {
  if (!team_heard_) team_heard_ = table_.known() >= settings_.comms.wait_for_neighbours;
  return team_heard_;
}

bool AgentLoop::serve_lockstep() {
  // Read before looking, so an arrival between the look and the wait is not slept through.
  const std::uint64_t seen = link_.arrivals();
  if (poll_lockstep()) return true;
  if (set_up_ && !shut_down_) (void)link_.wait_arrival(seen, kLockstepWait_ns);
  return false;
}

void AgentLoop::tick_monotonic(double now_s, std::uint64_t overruns) {
  if (!set_up_ || shut_down_) return;
  const auto rounds = static_cast<std::uint64_t>(consensus_rounds(settings_.robot.connectivity));
  const bool control_due = monotonic_calls_++ % rounds == 0;
  const double t_s = monotonic_time_s(now_s);
  take_missions(t_s);
  take_mocap(t_s + settings_.period_s);
  if (!control_due) {
    if (connectivity_on()) {
      consensus_round(t_s);
      publish(to_msg(controller_.connectivity_message()));
    }
    return;
  }
  // Overruns of the calls between two ticks show in the tick's fault bit.
  const bool overrun = overruns > counters_.loop_overruns;
  counters_.loop_overruns = overruns;
  tick_faults_ = overrun ? kFaultLoopOverrun : 0u;
  update_overrun_hold(overrun);
  tick(t_s, 0, false);
}

void AgentLoop::update_overrun_hold(bool late) {
  std::int32_t& streak = late ? late_ticks_in_a_row_ : timely_ticks_in_a_row_;
  if (streak < kMaxOverrunTicks) ++streak;
  (late ? timely_ticks_in_a_row_ : late_ticks_in_a_row_) = 0;
  const OverrunPolicy& policy = settings_.overrun;
  if (policy.hold_after_ticks > 0 && late_ticks_in_a_row_ >= policy.hold_after_ticks) overrun_hold_ = true;
  if (overrun_hold_ && timely_ticks_in_a_row_ >= policy.release_after_ticks) overrun_hold_ = false;
}

void AgentLoop::note_clock_sync(bool synchronised, double max_error_s) {
  if (settings_.time.base != TimeBase::wall) return;
  const bool known = synchronised && std::isfinite(max_error_s) && max_error_s >= 0.0;
  clock_error_us_ = known ? static_cast<std::uint32_t>(std::min(max_error_s * 1e6, 4294967294.0)) : dfcov_msg_kClockErrorUnknown;
  clock_trusted_ = settings_.time.check == ClockCheck::off || (known && max_error_s <= settings_.time.max_clock_error_s);
}

void AgentLoop::note_cycle_ns(std::int64_t cycle_ns) {
  if (cycle_ns > worst_cycle_ns_) worst_cycle_ns_ = cycle_ns;
}

double AgentLoop::monotonic_time_s(double now_s) {
  if (first_now_s_ < 0.0) first_now_s_ = now_s;
  const bool wall = settings_.time.base == TimeBase::wall;
  dfcov_msg_SimClock clock{};
  while (link_.take(clock)) {
    // Once we follow our run's clock, one that disagrees with our own count by more than
    // kClockJump_s is not the simulator's pace but someone else's clock: taking a forged far
    // future would make every true stamp look old, for good.
    const bool jump = has_clock_ && !(std::fabs(clock.time_s - (clock_time_s_ + (now_s - clock_arrival_s_))) <= kClockJump_s);
    if (wall || clock.run_id != settings_.time.run_id || !std::isfinite(clock.time_s) || jump) {
      ++counters_.clock_ignored;
      continue;
    }
    has_clock_ = true;
    // On the simulator's host every process reads one CLOCK_MONOTONIC, so the epoch puts every
    // agent on the same time. Without it each would count from when it took its clock, late by
    // its own delivery delay, and their stamps would disagree by the difference: under load
    // fresh poses read as from the future and old ones as younger than they are. An epoch that
    // disagrees with the clock's own time by more than kClockJump_s is another host's clock.
    const double epoch_time_s = now_s - 1e-9 * static_cast<double>(clock.monotonic_epoch_ns);
    const bool epoch_usable = clock.monotonic_epoch_ns > 0 && std::fabs(epoch_time_s - clock.time_s) <= kClockJump_s;
    clock_time_s_ = epoch_usable ? epoch_time_s : clock.time_s;
    clock_arrival_s_ = now_s;
  }
  // The wall clock is every robot's already. On the simulator's time base: its epoch when there
  // is one, so every agent's stamps compare; else our own. dfsim starts its agents seconds
  // apart and the run's time at 0 after the last has joined, so a count from our first tick
  // would be ahead of the run's: our time would stand still (it never goes back) and our stamps
  // read as from the future, for as long as we started early. Below 0, the first clock only
  // moves it forward.
  const double pre_clock_lead_s = settings_.time.run_id != 0 ? kPreClockLead_s : 0.0;
  double t_s = wall        ? now_s
               : has_clock_ ? clock_time_s_ + (now_s - clock_arrival_s_)
                            : now_s - first_now_s_ - pre_clock_lead_s;
  // A SimClock behind our extrapolation: time does not go back (from our first tick on).
  if (counters_.ticks > 0 && t_s < last_t_s_) t_s = last_t_s_;
  return t_s;
}

void AgentLoop::act(const ctrl::Command& command, double t_s, bool hold) {
  if (settings_.can.ideal()) {
    if (ctrl::is_second_order(command.dynamics) && hold) {
      // An ideal hold: the wheels stop at once (a zero force would let the body coast on).
      odometry_ = pose_;
      odometry_velocity_ = ctrl::Velocity{};
    } else if (ctrl::is_second_order(command.dynamics)) {
      // The controller's own model of the body: ideal actuation has no other.
      const ctrl::MotionState next =
          ctrl::predict_state({pose_, velocity_}, command, settings_.robot.body, settings_.period_s);
      odometry_ = next.pose;
      odometry_velocity_ = next.velocity;
    } else {
      odometry_ = ctrl::predict_pose(pose_, command, settings_.period_s);
    }
    return;
  }
  if (!base_started_) {
    (void)base_.start(t_s);
    base_started_ = true;
  }
  // The drives e-stop on the edge, ahead of any queued set-point, and are brought up again
  // only once the operator has released every EStop that applies to us.
  if (estopped() != base_estopped_) {
    (void)(estopped() ? base_.estop(t_s) : base_.clear_errors_and_restart(t_s));
    base_estopped_ = estopped();
  }
  if (base_.torque_mode()) {
    if (hold) {
      // Torque mode's stop: the drives hold the wheels at rest; a zero wrench would let the
      // robot roll on.
      base_.hold_still();
    } else if (!is_ok(command_wrench(base_, command))) {
      ++counters_.wrench_refusals;  // the base dropped it and holds still
    }
  } else if (command.dynamics == ctrl::DynamicsKind::unicycle) {
    (void)base_.command_unicycle(command.forward_mps, command.turn_radps);
  } else {
    (void)base_.command_world_velocity(command.velocity_mps.x(), command.velocity_mps.y(), command.turn_radps);
  }
  const std::uint32_t failures_before = bus_.counters().send_failures;
  (void)bus_.transmit(t_s);
  if (bus_.counters().send_failures != failures_before) {
    ++counters_.can_transmit_failures;
    tick_faults_ |= kFaultCanTransmit;
  }
}

void AgentLoop::tick(double t_s, std::uint64_t step, bool lockstep) {
  if (lockstep) tick_faults_ = 0;
  ++counters_.ticks;
  last_t_s_ = t_s;
  // (a) the drives' frames of the past period
  if (!settings_.can.ideal()) bus_.receive(t_s);
  // (b, c) missions and the fix were taken by the caller; the pose, then the team around it
  pose_ = sense_pose(t_s);
  const bool second_order = ctrl::is_second_order(settings_.robot.dynamics);
  const bool velocity_known = !second_order || sense_velocity(t_s);
  table_.set_own_pose(pose_);
  take_scans(t_s);
  take_neighbours(t_s);
  // Round 0 of the period's consensus rounds, at our new pose: the tick uses its estimate.
  state_due_ = connectivity_on();
  if (state_due_) {
    consensus_round(t_s);
  } else {
    take_connectivity(t_s);
  }

  // (d) the controller
  ctrl::TickReport report;
  ctrl::Command command = ctrl::Command::stop(settings_.robot.dynamics);
  bool hold = !has_mission_;
  if (has_mission_) {
    const Status s = controller_.tick({t_s, pose_, table_.neighbours(t_s), velocity_}, report);
    if (!is_ok(s)) {
      ++counters_.controller_errors;
      tick_faults_ |= kFaultControllerError;
      hold = true;
    }
    command = report.command;
    mode_ = report.mode;
    take_coverage(t_s);
  } else {
    tick_faults_ |= kFaultNoMission;
    mode_ = ctrl::Mode::stopped;
    report.mode = mode_;
    take_coverage(t_s);
  }
  // (e) the base: a controller that cannot move it still ticks; the fault is reported. An
  // operator's EStop overrides everything the controller wants.
  const auto stop_by_rule = [&](std::uint32_t fault, std::uint64_t& ticks_counter) {
    command = ctrl::Command::stop(settings_.robot.dynamics);
    mode_ = ctrl::Mode::stopped;
    report.mode = mode_;
    hold = true;
    tick_faults_ |= fault;
    ++ticks_counter;
  };
  // A law fed a wrong velocity would push the robot anywhere: held still until it is known.
  if (!velocity_known) stop_by_rule(kFaultVelocityUnknown, counters_.velocity_unknown_ticks);
  if (!update_team_heard()) stop_by_rule(kFaultTeamIncomplete, counters_.team_wait_ticks);
  if (overrun_hold_) stop_by_rule(kFaultOverrunHold, counters_.overrun_hold_ticks);
  // Stamps compared with a clock of unknown error could make a near neighbour's pose look
  // fresh when it is not: the guard's margins would be short.
  if (!clock_trusted_) stop_by_rule(kFaultClockUntrusted, counters_.clock_untrusted_ticks);
  take_estops();
  if (estopped()) stop_by_rule(kFaultEStop, counters_.estop_ticks);
  act(command, t_s, hold);
  if (!settings_.can.ideal() && !base_.health().ok) {
    tick_faults_ |= kFaultBaseUnhealthy;
    ++counters_.base_unhealthy_ticks;
  }
  if (mission_fault_) tick_faults_ |= kFaultMissionRejected;
  if (link_.id_conflicts() > 0) tick_faults_ |= kFaultIdConflict;
  // (f) tell, StepDone last; all of it in one round of the I/O thread
  link_.hold_wakes();
  // Our descriptor again now and then: a neighbour whose full table refused it at first takes
  // it once a silent entry has been forgotten (NeighbourTable::add_descriptor).
  if (t_s - last_descriptor_s_ >= kDescriptorRepeat_s) {
    publish(descriptor_msg(settings_.robot));
    last_descriptor_s_ = t_s;
  }
  tell(t_s, report);
  // Lockstep: the world waits for it. Monotonic without drives: it is how the simulator learns
  // the command to move us by (the latest one, numbered by our ticks).
  if (lockstep || settings_.can.ideal()) {
    dfcov_msg_StepDone done{};
    done.agent_id = settings_.agent_id;
    done.step = lockstep ? step : counters_.ticks;
    done.command_dynamics = static_cast<std::uint8_t>(command.dynamics);
    done.command_vx_mps = command.velocity_mps.x();
    done.command_vy_mps = command.velocity_mps.y();
    done.command_forward_mps = command.forward_mps;
    done.command_turn_radps = command.turn_radps;
    done.input_power = report.input_power;
    publish(done);
  }
  link_.release_wakes();
}

// A claim changes only when the agent switches, and a receiver keeps one for
// claim_timeout_s: sent on every change, and repeated four times per timeout so a receiver
// never forgets a claim that still holds. Sent every tick, it was a reliable sample to every
// neighbour each period, about a fifth of the team's traffic, carrying nothing new.
void AgentLoop::publish_claim_if_due(const dfcov_msg_WaypointClaim& claim, double t_s) {
  const double repeat_s = 0.25 * settings_.robot.switching.claim_timeout_s;
  const bool moved = claim.x_m != last_claim_.x_m || claim.y_m != last_claim_.y_m;
  const bool changed = !claim_sent_ || claim.active != last_claim_.active || (claim.active && moved);
  if (!changed && t_s - last_claim_.time_s < repeat_s) return;
  publish(claim);
  last_claim_ = claim;
  claim_sent_ = true;
}

static_assert(4.0 * kStatusRepeat_s <= dds::kLivenessDeadline_s, "a live robot's AgentStatus must beat its deadline");

void AgentLoop::tell(double t_s, const ctrl::TickReport& report) {
  dfcov_msg_AgentPose pose{};
  pose.agent_id = settings_.agent_id;
  pose.time_s = t_s;
  pose.x_m = pose_.x_m;
  pose.y_m = pose_.y_m;
  pose.theta_rad = pose_.theta_rad;
  pose.mode = static_cast<std::uint8_t>(mode_);
  publish(pose);
  if (has_mission_ && time_varying_) {
    publish(to_msg(controller_.own_sample()));
    for (std::int32_t i = 0; i < settings_.comms.tiles_per_tick; ++i) {
      if (!is_ok(controller_.next_tile(tile_))) break;
      to_msg(tile_, tile_msg_);
      publish(tile_msg_);
    }
    publish_claim_if_due(to_msg(controller_.own_claim()), t_s);
  }
  if (state_due_) publish(to_msg(controller_.connectivity_message()));
  faults_ = tick_faults_;
  dfcov_msg_AgentStatus status{};
  status.agent_id = settings_.agent_id;
  status.time_s = t_s;
  status.mode = static_cast<std::uint8_t>(mode_);
  status.mission_id = has_mission_ ? current_mission_id_ : 0u;
  status.clock_error_us = clock_error_us_;
  status.local_error = report.xi_local;
  status.loop_overruns = static_cast<std::uint32_t>(counters_.loop_overruns);
  constexpr std::int64_t kMaxMicroseconds = 0xffffffffLL;
  status.worst_cycle_us = static_cast<std::uint32_t>(std::min(worst_cycle_ns_ / 1000, kMaxMicroseconds));
  status.faults = faults_;
  status.rejected_samples = verdicts_.rejected();
  status.controller_errors = static_cast<std::uint32_t>(counters_.controller_errors);
  status.scans_used = static_cast<std::uint32_t>(counters_.scans_used);
  // Each drive's state and error, for an operator's monitor; none under ideal actuation.
  if (!settings_.can.ideal()) fill_drive_status(base_, status);
  publish_status_if_due(status, t_s);
}

void AgentLoop::publish_status_if_due(const dfcov_msg_AgentStatus& status, double t_s) {
  // 1 µs of slack: five 50 ms periods must count as 0.25 s whatever the rounding of the stamps.
  constexpr double kSlack_s = 1e-6;
  const bool due = t_s - last_status_.time_s >= kStatusRepeat_s - kSlack_s;
  if (status_sent_ && !due && !status_has_news(status, last_status_)) return;
  publish(status);
  last_status_ = status;
  status_sent_ = true;
}

void AgentLoop::shutdown() {
  if (!set_up_ || shut_down_) return;
  shut_down_ = true;
  if (!settings_.can.ideal()) {
    // Zero, then idle, flushed out over a few periods of the clock we were on.
    (void)base_.stop(last_t_s_);
    for (int i = 1; i <= 3; ++i) (void)bus_.transmit(last_t_s_ + 1e-3 * i);
  }
  link_.stop();
}

}  // namespace dfcov::agent
