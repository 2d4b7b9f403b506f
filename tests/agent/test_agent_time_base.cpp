// The loop's time base (docs/time-base.md).
// Simulator time base: an agent follows only the SimClock of its own run (run_id, written by
// dfsim into every agent file); in monotonic mode, once it follows its run's clock, one that
// jumps by more than AgentLoop::kClockJump_s is ignored, so a forged far future cannot make every
// true stamp look old. Wall time base: the stamps are the caller's (dfagent: the synchronised
// wall clock), SimClocks are ignored, and the robot holds still while the clock is not trusted.
// Missions: an id more than kMissionIdLeadS ahead of the clock is refused, so one forged id
// cannot lock later missions out. AgentStatus carries the mission id and the clock's error.
#include <chrono>
#include <memory>

#include "dds_test_support.hpp"
#include "dfcov/agent/agent_loop.hpp"
#include "dfcov/agent/fault_bits.hpp"
#include "loop_test_rig.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Status;
using dfcov::agent::AgentLoop;
using dfcov::agent::AgentSettings;
using dfcov::agent::ClockCheck;
using dfcov::agent::ClockKind;
using dfcov::agent::kFaultClockUntrusted;
using dfcov::agent::TimeBase;
using dfcov::agent::Verdict;
using dfcov::dds::DdsLink;
using dfcov::test::MonotonicAgent;
using dfcov::test::rig_moved_m;
using dfcov::test::rig_peer_link;
using dfcov::test::rig_settings;

dfcov_msg_SimClock sim_clock(std::uint64_t run_id, std::uint64_t step, double time_s) {
  dfcov_msg_SimClock c{};
  c.run_id = run_id;
  c.step = step;
  c.time_s = time_s;
  c.period_s = dfcov::test::kRigPeriod_s;
  return c;
}

// The newest AgentStatus of agent 1 the peer has heard, if any since the last call.
bool take_status(DdsLink& peer, dfcov_msg_AgentStatus& latest) {
  bool any = false;
  dfcov_msg_AgentStatus s{};
  while (peer.take(s)) {
    if (s.agent_id != 1) continue;
    latest = s;
    any = true;
  }
  return any;
}

// Ticks until a status arrives whose time is at least `from_s`; that status.
dfcov_msg_AgentStatus status_from(MonotonicAgent& agent, double from_s) {
  dfcov_msg_AgentStatus latest{};
  latest.time_s = -1.0;
  (void)agent.tick_until([&] { return take_status(*agent.peer2, latest) && latest.time_s >= from_s; });
  return latest;
}

template <typename Done>
bool serve_until(AgentLoop& loop, Done done, double wall_s) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(wall_s);
  while (!done() && std::chrono::steady_clock::now() < give_up) (void)loop.serve_lockstep();
  return done();
}

void lockstep_follows_only_its_runs_clock(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  AgentSettings settings = rig_settings(domain, ClockKind::lockstep, 0);
  settings.time.run_id = 77;
  auto loop = std::make_unique<AgentLoop>();
  assert_int_equal(static_cast<int>(loop->setup(settings)), static_cast<int>(Status::ok));
  auto peer = rig_peer_link(domain, 2);
  assert_true(peer != nullptr);
  assert_int_equal(static_cast<int>(peer->publish(dfcov::test::mission_msg(1, 0))), 0);
  assert_true(serve_until(*loop, [&] { return loop->joined(); }, 10.0));

  // Another run's step 1: the right step and time, the wrong run.
  const std::uint64_t ignored = loop->counters().clock_ignored;
  assert_int_equal(static_cast<int>(peer->publish(sim_clock(78, 1, 0.05))), 0);
  assert_true(serve_until(*loop, [&] { return loop->counters().clock_ignored > ignored; }, 10.0));
  assert_int_equal(loop->counters().ticks, 0);
  // Ours.
  assert_int_equal(static_cast<int>(peer->publish(sim_clock(77, 1, 0.05))), 0);
  assert_true(serve_until(*loop, [&] { return loop->counters().ticks == 1; }, 10.0));
  assert_int_equal(loop->counters().last_step, 1);
  loop->shutdown();
}

void monotonic_keeps_to_its_runs_epoch(void** /*state*/) {
  AgentSettings settings = rig_settings(dfcov::test::private_domain_id(), ClockKind::monotonic, 0);
  settings.time.run_id = 5;
  MonotonicAgent agent;
  assert_true(agent.start(settings));
  AgentLoop& loop = *agent.loop;
  // Before any clock: its own count from its first tick (a few ticks), below 0 in a dfsim run.
  const double count_s = status_from(agent, -AgentLoop::kPreClockLead_s).time_s + AgentLoop::kPreClockLead_s;
  std::printf("count before the clock: %.9f s\n", count_s);
  assert_true(count_s > -1e-9 && count_s < 5.0);
  // The run's clock sets the epoch.
  assert_int_equal(static_cast<int>(agent.peer2->publish(sim_clock(5, 200, 10.0))), 0);
  const dfcov_msg_AgentStatus on_epoch = status_from(agent, 10.0);
  assert_true(on_epoch.time_s >= 10.0 && on_epoch.time_s < 12.0);
  // A far future of the same run, then another run's clock: neither is taken.
  for (const dfcov_msg_SimClock& forged : {sim_clock(5, 20'000'000, 1e6), sim_clock(9, 210, 500.0)}) {
    const std::uint64_t ignored = loop.counters().clock_ignored;
    assert_int_equal(static_cast<int>(agent.peer2->publish(forged)), 0);
    assert_true(agent.tick_until([&] { return loop.counters().clock_ignored > ignored; }));
  }
  const dfcov_msg_AgentStatus after = status_from(agent, on_epoch.time_s);
  assert_true(after.time_s < 20.0);
  // A clock of the run at the simulator's pace (half a second off) is still followed: time
  // never goes back, so it moves on from at least where it was.
  const double at_s = after.time_s + 0.5;
  assert_int_equal(static_cast<int>(agent.peer2->publish(sim_clock(5, 300, at_s))), 0);
  assert_true(status_from(agent, at_s).time_s < at_s + 2.0);
  loop.shutdown();
}

// The clock of a real-time run carries the simulator host's monotonic epoch: an agent that takes
// it late reads the host's time, not the clock's stamp. Here the step of time 10.0 was sent
// 0.8 s before the agent took it; with the stamp alone its time would start at 10.0. An epoch
// that disagrees with the stamp by more than kClockJump_s is another host's, and is not used.
void a_late_clock_reads_the_simulator_hosts_time(void** /*state*/) {
  for (const double epoch_says_s : {10.8, 50.0}) {
    AgentSettings settings = rig_settings(dfcov::test::private_domain_id(), ClockKind::monotonic, 0);
    settings.time.run_id = 5;
    MonotonicAgent agent;
    assert_true(agent.start(settings));
    dfcov_msg_SimClock clock = sim_clock(5, 200, 10.0);
    clock.monotonic_epoch_ns = static_cast<std::int64_t>((agent.now_s - epoch_says_s) * 1e9);
    assert_int_equal(static_cast<int>(agent.peer2->publish(clock)), 0);
    const double t_s = status_from(agent, 10.0).time_s;
    if (epoch_says_s < 20.0) {
      assert_true(t_s >= 10.8 - 1e-6 && t_s < 12.0);
    } else {
      assert_true(t_s >= 10.0 && t_s < 10.8);
    }
    agent.loop->shutdown();
  }
}

// dfsim starts its agents seconds apart and the run's time at 0 once all have joined. An agent
// that has counted 10 s before its run's first clock takes the run's time: were its count ahead,
// time (which never goes back) would stand still for 10 s and every stamp read as from the future.
void an_agent_started_early_takes_the_runs_time(void** /*state*/) {
  AgentSettings settings = rig_settings(dfcov::test::private_domain_id(), ClockKind::monotonic, 0);
  settings.time.run_id = 5;
  MonotonicAgent agent;
  assert_true(agent.start(settings));
  const double started_s = agent.now_s;
  while (agent.now_s < started_s + 10.0) agent.tick();
  assert_int_equal(static_cast<int>(agent.peer2->publish(sim_clock(5, 1, 0.05))), 0);
  const dfcov_msg_AgentStatus on_clock = status_from(agent, 0.05);
  assert_true(on_clock.time_s >= 0.05 && on_clock.time_s < 2.0);
  agent.loop->shutdown();
}

void wall_clock_robot_holds_until_its_clock_is_trusted(void** /*state*/) {
  AgentSettings settings = rig_settings(dfcov::test::private_domain_id(), ClockKind::monotonic, 0);
  settings.time.base = TimeBase::wall;
  settings.time.check = ClockCheck::require;
  settings.time.max_clock_error_s = 0.01;
  MonotonicAgent agent;
  assert_true(agent.start(settings));
  AgentLoop& loop = *agent.loop;
  // Never told about the clock: held, the error unknown.
  for (int i = 0; i < 20; ++i) agent.tick();
  assert_true((loop.faults() & kFaultClockUntrusted) != 0);
  assert_true(rig_moved_m(loop) == 0.0);
  assert_true(loop.counters().clock_untrusted_ticks >= 20);
  dfcov_msg_AgentStatus status = status_from(agent, 0.0);
  assert_int_equal(status.clock_error_us, dfcov_msg_kClockErrorUnknown);
  assert_int_equal(status.mission_id, 1);
  // The stamps are the caller's clock (here the rig's, from 100 s).
  assert_true(status.time_s >= 100.0 && status.time_s <= agent.now_s);
  // Unsynchronised, then synchronised with too large an error: still held.
  loop.note_clock_sync(false, 0.001);
  for (int i = 0; i < 5; ++i) agent.tick();
  assert_true(rig_moved_m(loop) == 0.0);
  loop.note_clock_sync(true, 0.05);
  for (int i = 0; i < 5; ++i) agent.tick();
  assert_true(rig_moved_m(loop) == 0.0);
  assert_int_equal(status_from(agent, 0.0).clock_error_us, 50000);
  // Within the limit: it drives.
  loop.note_clock_sync(true, 0.002);
  for (int i = 0; i < 20; ++i) agent.tick();
  assert_true((loop.faults() & kFaultClockUntrusted) == 0);
  assert_true(rig_moved_m(loop) > 0.05);
  assert_int_equal(status_from(agent, 0.0).clock_error_us, 2000);
  // A simulator's clock is not the wall clock: ignored.
  const std::uint64_t ignored = loop.counters().clock_ignored;
  assert_int_equal(static_cast<int>(agent.peer2->publish(sim_clock(0, 100'000, 5000.0))), 0);
  assert_true(agent.tick_until([&] { return loop.counters().clock_ignored > ignored; }));
  assert_true(status_from(agent, 0.0).time_s < 1000.0);
  // Synchronisation lost: held again, exactly where it was.
  loop.note_clock_sync(false, 0.0);
  agent.tick();
  const dfcov::Pose held = loop.pose();
  for (int i = 0; i < 5; ++i) agent.tick();
  assert_true(loop.pose().x_m == held.x_m && loop.pose().y_m == held.y_m && loop.pose().theta_rad == held.theta_rad);
  loop.shutdown();
}

void clock_check_off_drives_on_an_unknown_clock(void** /*state*/) {
  AgentSettings settings = rig_settings(dfcov::test::private_domain_id(), ClockKind::monotonic, 0);
  settings.time.base = TimeBase::wall;
  settings.time.check = ClockCheck::off;
  MonotonicAgent agent;
  assert_true(agent.start(settings));
  for (int i = 0; i < 20; ++i) agent.tick();
  assert_true(rig_moved_m(*agent.loop) > 0.05);
  assert_true((agent.loop->faults() & kFaultClockUntrusted) == 0);
  assert_int_equal(agent.loop->counters().clock_untrusted_ticks, 0);
  agent.loop->shutdown();
}

void a_mission_id_far_ahead_is_refused(void** /*state*/) {
  MonotonicAgent agent;
  assert_true(agent.start(rig_settings(dfcov::test::private_domain_id(), ClockKind::monotonic, 0)));
  AgentLoop& loop = *agent.loop;
  assert_int_equal(loop.mission_id(), 1);
  // Near 2^32: taken, it would refuse every later mission.
  assert_int_equal(static_cast<int>(agent.peer2->publish(dfcov::test::mission_msg(0xFFFFFFFFu, 0))), 0);
  assert_true(agent.tick_until([&] { return loop.counters().missions_ahead == 1; }));
  assert_int_equal(loop.mission_id(), 1);
  assert_int_equal(loop.verdicts().of(Verdict::future), 1);
  // The next true mission still gets in.
  assert_int_equal(static_cast<int>(agent.peer2->publish(dfcov::test::mission_msg(2, 0))), 0);
  assert_true(agent.tick_until([&] { return loop.mission_id() == 2; }));
  assert_int_equal(status_from(agent, 0.0).mission_id, 2);
  assert_int_equal(status_from(agent, 0.0).clock_error_us, 0);  // the simulator's time base
  loop.shutdown();
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(lockstep_follows_only_its_runs_clock),
      cmocka_unit_test(monotonic_keeps_to_its_runs_epoch),
      cmocka_unit_test(a_late_clock_reads_the_simulator_hosts_time),
      cmocka_unit_test(an_agent_started_early_takes_the_runs_time),
      cmocka_unit_test(wall_clock_robot_holds_until_its_clock_is_trusted),
      cmocka_unit_test(clock_check_off_drives_on_an_unknown_clock),
      cmocka_unit_test(a_mission_id_far_ahead_is_refused),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
