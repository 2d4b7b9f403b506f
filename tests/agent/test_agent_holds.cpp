// The loop's stops by rule (docs/agent.md).
// comms.wait_for_neighbours ("Waiting for the team"): an agent does not move until it has
// heard every other member's descriptor, because its safety guard cannot keep clear of a body
// it has never heard of (over a lossy radio, DDS discovery can leave two robots strangers for
// seconds). Lockstep: no StepDone{0} ("ready") while a member is missing, so the world's join
// waits; ready once the last descriptor arrives. Monotonic: every tick before that is a stop
// with the team_incomplete fault, and the robot drives from the first tick after it.
// The overrun policy ("Overruns"): ticks that keep coming late hold the robot still, from the
// hold_after_ticks-th late tick in a row until release_after_ticks ticks in a row were on time.
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "dds_test_support.hpp"
#include "loop_test_rig.hpp"
#include "dfcov/agent/agent_loop.hpp"
#include "dfcov/agent/fault_bits.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Status;
using dfcov::agent::AgentLoop;
using dfcov::agent::AgentSettings;
using dfcov::agent::ClockKind;
using dfcov::agent::kFaultLoopOverrun;
using dfcov::agent::kFaultOverrunHold;
using dfcov::agent::kFaultTeamIncomplete;
using dfcov::dds::DdsLink;

using dfcov::test::MonotonicAgent;
using dfcov::test::rig_moved_m;
using dfcov::test::rig_peer_link;
using dfcov::test::rig_settings;

bool ready_seen(DdsLink& link) {
  bool seen = false;
  dfcov_msg_StepDone done{};
  while (link.take(done)) seen = seen || (done.agent_id == 1 && done.step == 0);
  return seen;
}

void lockstep_is_not_ready_until_the_whole_team_is_heard(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  auto loop = std::make_unique<AgentLoop>();
  assert_int_equal(static_cast<int>(loop->setup(rig_settings(domain, ClockKind::lockstep, 2))),
                   static_cast<int>(Status::ok));
  auto peer2 = rig_peer_link(domain, 2);
  assert_true(peer2 != nullptr);
  assert_int_equal(static_cast<int>(peer2->publish(dfcov::test::mission_msg(1, 0))), 0);
  assert_int_equal(static_cast<int>(peer2->publish(dfcov::test::peer_descriptor(2))), 0);

  // Two seconds with the mission and one of the two others: heard, but not ready.
  bool early_ready = false;
  const auto waited = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (std::chrono::steady_clock::now() < waited) {
    (void)loop->serve_lockstep();
    early_ready = early_ready || ready_seen(*peer2);
  }
  assert_true(loop->has_mission());
  assert_int_equal(loop->neighbours_known(), 1);
  assert_false(loop->team_heard());
  assert_false(loop->joined());
  assert_false(early_ready);

  // The third member speaks: ready follows.
  auto peer3 = rig_peer_link(domain, 3);
  assert_true(peer3 != nullptr);
  assert_int_equal(static_cast<int>(peer3->publish(dfcov::test::peer_descriptor(3))), 0);
  bool ready = false;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!ready && std::chrono::steady_clock::now() < give_up) {
    (void)loop->serve_lockstep();
    ready = ready_seen(*peer2);
  }
  assert_true(ready);
  assert_true(loop->joined());
  assert_true(loop->team_heard());
  assert_int_equal(loop->neighbours_known(), 2);
  loop->shutdown();
}

void monotonic_holds_still_until_the_whole_team_is_heard(void** /*state*/) {
  MonotonicAgent agent;
  assert_true(agent.start(rig_settings(dfcov::test::private_domain_id(), ClockKind::monotonic, 1)));
  AgentLoop* loop = agent.loop.get();
  for (int i = 0; i < 40; ++i) agent.tick();
  // Uniform deployment from a corner of the area pulls hard; only the wait keeps it there.
  assert_true((loop->faults() & kFaultTeamIncomplete) != 0);
  assert_true(loop->counters().team_wait_ticks >= 40);
  assert_true(rig_moved_m(*loop) == 0.0);
  assert_int_equal(static_cast<int>(loop->mode()), static_cast<int>(dfcov::ctrl::Mode::stopped));

  assert_int_equal(static_cast<int>(agent.peer2->publish(dfcov::test::peer_descriptor(2))), 0);
  for (int i = 0; i < 4000 && !loop->team_heard(); ++i) agent.tick();
  assert_true(loop->team_heard());
  const std::uint64_t waited = loop->counters().team_wait_ticks;
  for (int i = 0; i < 20; ++i) agent.tick();
  assert_true((loop->faults() & kFaultTeamIncomplete) == 0);
  assert_int_equal(loop->counters().team_wait_ticks, waited);
  assert_true(rig_moved_m(*loop) > 0.05);
  loop->shutdown();
}

void late_ticks_hold_the_robot_until_they_come_on_time(void** /*state*/) {
  AgentSettings settings = rig_settings(dfcov::test::private_domain_id(), ClockKind::monotonic, 0);
  settings.overrun.hold_after_ticks = 3;
  settings.overrun.release_after_ticks = 5;
  MonotonicAgent agent;
  assert_true(agent.start(settings));
  AgentLoop* loop = agent.loop.get();
  const auto tick = [&agent](bool late) { agent.tick(late); };
  for (int i = 0; i < 5; ++i) tick(false);
  assert_true(rig_moved_m(*loop) > 0.0);
  // Two late ticks: flagged, still driving.
  double before_m = rig_moved_m(*loop);
  tick(true);
  tick(true);
  assert_true((loop->faults() & kFaultLoopOverrun) != 0);
  assert_true((loop->faults() & kFaultOverrunHold) == 0);
  assert_true(rig_moved_m(*loop) != before_m);
  // The third in a row: held, and held through four timely ticks.
  tick(true);
  assert_true((loop->faults() & kFaultOverrunHold) != 0);
  const dfcov::Pose held = loop->pose();
  for (int i = 0; i < 4; ++i) {
    tick(false);
    assert_true((loop->faults() & kFaultOverrunHold) != 0);
    assert_true((loop->faults() & kFaultLoopOverrun) == 0);
  }
  assert_true(loop->pose().x_m == held.x_m && loop->pose().y_m == held.y_m && loop->pose().theta_rad == held.theta_rad);
  assert_int_equal(loop->counters().overrun_hold_ticks, 5);
  // The fifth timely tick releases it.
  before_m = rig_moved_m(*loop);
  for (int i = 0; i < 3; ++i) tick(false);
  assert_true((loop->faults() & kFaultOverrunHold) == 0);
  assert_true(rig_moved_m(*loop) != before_m);
  assert_int_equal(loop->counters().overrun_hold_ticks, 5);
  // A late tick between timely ones starts the count again: two late, one timely, two late.
  tick(true);
  tick(true);
  tick(false);
  tick(true);
  tick(true);
  assert_true((loop->faults() & kFaultOverrunHold) == 0);
  loop->note_cycle_ns(1234567);
  loop->note_cycle_ns(1000);
  assert_int_equal(loop->worst_cycle_ns(), 1234567);
  loop->shutdown();
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(lockstep_is_not_ready_until_the_whole_team_is_heard),
      cmocka_unit_test(monotonic_holds_still_until_the_whole_team_is_heard),
      cmocka_unit_test(late_ticks_hold_the_robot_until_they_come_on_time),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
