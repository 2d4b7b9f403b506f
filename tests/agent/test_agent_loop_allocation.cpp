// The agent's run phase does not touch the heap. AgentLoop (what dfagent's main() drives) runs
// on this test's main thread for more than 2,000 lockstep ticks with ideal actuation, while a
// fake simulator on a second thread with its own DdsLink plays the world: Mission (effective
// coverage, then a second mission at run time), the peer's descriptor, and every step the peer's
// pose, coverage sample, tile, claim and consensus state, a motion-capture fix, a proximity scan
// (a wall ahead: returns and free beams, so the obstacle memory inserts, erases and marks cells),
// SimClock; it
// waits for StepDone, then announces the step's second consensus round and waits for the
// agent's state of it (connectivity on, two rounds per period).
// Only allocations made on the loop thread are counted (tests/dds/thread_counting_allocator.hpp):
// Cyclone's and the links' I/O threads allocate as they like. Messages must have flowed and the
// second mission must have been applied, or the test proves nothing.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <thread>

#include "agent_test_support.hpp"
#include "dds_test_support.hpp"
#include "dfcov/agent/agent_loop.hpp"
#include "dfcov/agent/consensus_rounds.hpp"
#include "dfcov/controller/estimate/coverage_tile.hpp"
#include "thread_counting_allocator.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Status;
using dfcov::agent::AgentLoop;
using dfcov::agent::AgentSettings;
using dfcov::agent::Verdict;
using dfcov::dds::DdsLink;
using dfcov::dds::LinkConfig;
using dfcov::dds::Topic;
using dfcov::dds::topic_mask;

constexpr std::uint64_t kWarmSteps = 20;
constexpr std::uint64_t kArmedSteps = 2100;
constexpr std::uint64_t kSecondMissionStep = kWarmSteps + 1000;
constexpr double kPeriod_s = 0.05;
constexpr std::int32_t kRounds = 2;

AgentSettings settings_for(std::uint32_t domain) {
  AgentSettings s;
  s.agent_id = 1;
  s.domain_id = domain;
  s.period_s = kPeriod_s;
  s.robot.id = 1;
  s.robot.period_s = kPeriod_s;
  s.robot.dynamics = dfcov::ctrl::DynamicsKind::unicycle;
  s.robot.radii.safety_m = 0.5;
  s.robot.radii.detection_m = 2.0;
  s.start = dfcov::Pose{2.0, 2.5, 0.0};
  s.robot.connectivity.enabled = true;
  s.robot.connectivity.team_size = 2;
  s.robot.connectivity.rounds_per_period = kRounds;
  return s;
}

// The world, one step at a time, until `stop` or the last step.
// Until the agent's consensus state stamped time_s is in (or the wait gives up).
bool wait_state(DdsLink& sim, double time_s, std::atomic<bool>& stop) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!stop.load() && std::chrono::steady_clock::now() < give_up) {
    dfcov_msg_ConnectivityState state{};
    while (sim.take(state)) {
      if (state.time_s == time_s) return true;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  return false;
}

// 16 beams all round; those facing +x see a wall 3 m away, the others nothing within 5 m.
dfcov_msg_ProximityScan scan_at(double t_s) {
  constexpr float kPi = 3.14159265f;
  dfcov_msg_ProximityScan scan{};
  scan.agent_id = 1;
  scan.time_s = t_s;
  scan.max_range_m = 5.0f;
  scan.count = 16;
  for (std::size_t k = 0; k < scan.count; ++k) {
    const float bearing = 2.0f * kPi * static_cast<float>(k) / 16.0f - kPi;
    scan.bearings_rad[k] = bearing;
    scan.ranges_m[k] = std::cos(bearing) > 0.7f ? 3.0f / std::cos(bearing) : std::numeric_limits<float>::infinity();
  }
  return scan;
}

void play_simulator(DdsLink& sim, std::atomic<std::uint64_t>& answered, std::atomic<bool>& stop) {
  dfcov_msg_CoverageTile tile{};
  tile.source_id = 2;
  tile.coverage_per_count = dfcov::ctrl::tile_step_for(1.0);
  for (std::size_t i = 0; i < dfcov_msg_kTileCells; ++i) tile.counts[i] = static_cast<std::uint16_t>(i * 10);
  // Join: wait for the agent's "ready".
  std::uint64_t last_done = 0;
  bool ready = false;
  while (!ready && !stop.load()) {
    dfcov_msg_StepDone done{};
    while (sim.take(done)) ready = ready || done.step == 0;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  for (std::uint64_t k = 1; k <= kWarmSteps + kArmedSteps + 5 && !stop.load(); ++k) {
    const double t_s = static_cast<double>(k) * kPeriod_s;
    if (k == kSecondMissionStep) (void)sim.publish(dfcov::test::mission_msg(2, 0));
    dfcov_msg_AgentPose peer{};
    peer.agent_id = 2;
    peer.time_s = t_s;
    peer.x_m = 6.0 + 0.001 * static_cast<double>(k % 100);
    peer.y_m = 6.0;
    (void)sim.publish(peer);
    dfcov_msg_CoverageSample sample{};
    sample.source_id = 2;
    sample.time_s = t_s;
    sample.hold_s = kPeriod_s;
    sample.x_m = peer.x_m;
    sample.y_m = peer.y_m;
    sample.adf = dfcov::test::peer_descriptor(2).adf;
    (void)sim.publish(sample);
    tile.time_s = t_s;
    tile.tile_col = static_cast<std::int32_t>(k % 2);
    tile.tile_row = 0;
    if (k % 5 == 0) (void)sim.publish(tile);
    dfcov_msg_WaypointClaim claim{};
    claim.source_id = 2;
    claim.time_s = t_s;
    claim.x_m = 7.0;
    claim.y_m = 7.0;
    claim.active = (k / 50) % 2 == 0;
    (void)sim.publish(claim);
    dfcov_msg_MocapPose fix{};
    fix.agent_id = 1;
    fix.time_s = t_s;
    fix.x_m = 2.0 + 0.0001 * static_cast<double>(k % 1000);
    fix.y_m = 2.5;
    if (k % 3 == 0) (void)sim.publish(fix);
    (void)sim.publish(scan_at(t_s));
    dfcov_msg_ConnectivityState state{};
    state.source_id = 2;
    state.time_s = t_s - 0.5 * kPeriod_s;  // the peer's last round of the previous period
    state.x_m = peer.x_m;
    state.y_m = peer.y_m;
    state.state.x = 0.5;
    state.state.z_square = 0.6;
    (void)sim.publish(state);
    dfcov_msg_SimClock clock{};
    clock.step = k;
    clock.time_s = t_s;
    clock.period_s = kPeriod_s;
    (void)sim.publish(clock);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (last_done < k && !stop.load() && std::chrono::steady_clock::now() < give_up) {
      dfcov_msg_StepDone done{};
      while (sim.take(done)) last_done = done.step > last_done ? done.step : last_done;
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
    answered.store(last_done);
    if (last_done < k) return;  // the agent is stuck: the main thread's wait gives up
    clock.round = 1;
    (void)sim.publish(clock);
    if (!wait_state(sim, dfcov::agent::consensus_round_time_s(t_s, kPeriod_s, kRounds, 1), stop)) return;
  }
}

void run_phase_never_allocates(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  // The set-up phase: everything large, every DDS entity, before counting starts.
  auto loop = std::make_unique<AgentLoop>();
  assert_int_equal(static_cast<int>(loop->setup(settings_for(domain))), static_cast<int>(Status::ok));
  auto sim = std::make_unique<DdsLink>();
  LinkConfig sim_config;
  sim_config.agent_id = 2;
  sim_config.domain_id = domain;
  sim_config.publishes = topic_mask(Topic::agent_pose, Topic::agent_descriptor, Topic::coverage_sample,
                                    Topic::coverage_tile, Topic::waypoint_claim, Topic::mission, Topic::sim_clock,
                                    Topic::mocap_pose, Topic::proximity_scan, Topic::connectivity_state);
  sim_config.subscribes = topic_mask(Topic::step_done, Topic::connectivity_state);
  (void)sim_config.add_sensor_target(1);  // the agent under test
  assert_int_equal(static_cast<int>(sim->start(sim_config)), static_cast<int>(Status::ok));
  assert_int_equal(static_cast<int>(sim->publish(dfcov::test::mission_msg(1, 3))), 0);
  assert_int_equal(static_cast<int>(sim->publish(dfcov::test::peer_descriptor(2))), 0);

  std::atomic<std::uint64_t> answered{0};
  std::atomic<bool> stop{false};
  std::thread world([&] { play_simulator(*sim, answered, stop); });

  // dfagent's own lockstep loop, waits on the link included.
  const auto poll_until = [&](std::uint64_t ticks) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (loop->counters().ticks < ticks && std::chrono::steady_clock::now() < give_up) {
      (void)loop->serve_lockstep();
    }
  };
  poll_until(kWarmSteps);
  const bool warmed = loop->counters().ticks >= kWarmSteps;

  dfcov::test::thread_alloc::arm();
  if (warmed) poll_until(kWarmSteps + kArmedSteps);
  dfcov::test::thread_alloc::disarm();
  const std::size_t allocations = dfcov::test::thread_alloc::allocations();
  const std::size_t deallocations = dfcov::test::thread_alloc::deallocations();

  stop.store(true);
  world.join();
  const auto& c = loop->counters();
  const auto& v = loop->verdicts();
  std::printf("counting by %s: %zu allocations, %zu releases on the loop thread over %llu ticks\n",
              dfcov::test::thread_alloc::mechanism(), allocations, deallocations,
              static_cast<unsigned long long>(c.ticks - kWarmSteps));
  std::printf("accepted %u, rejected %u (stale %u), mocap fixes %llu, scans %llu, missions %llu, mission id %u\n",
              v.of(Verdict::accepted), v.rejected(), v.of(Verdict::stale),
              static_cast<unsigned long long>(c.mocap_fixes), static_cast<unsigned long long>(c.scans_used),
              static_cast<unsigned long long>(c.missions_applied), loop->mission_id());
  for (std::size_t i = 0; i < dfcov::agent::kVerdictCount; ++i) {
    std::printf(" %s=%u", dfcov::agent::verdict_name(static_cast<Verdict>(i)), v.of(static_cast<Verdict>(i)));
  }
  std::printf("\n");
  loop->shutdown();
  sim->stop();

  assert_true(warmed);
  assert_int_equal(allocations, 0);
  assert_int_equal(deallocations, 0);
  assert_true(c.ticks >= kWarmSteps + kArmedSteps);
  assert_true(answered.load() >= kWarmSteps + kArmedSteps - 1);
  // Real traffic went through the armed loop: the peer's messages, fixes, the second mission.
  assert_true(v.of(Verdict::accepted) > kArmedSteps);
  assert_true(c.mocap_fixes > kArmedSteps / 10);
  assert_true(c.scans_used > kArmedSteps * 9 / 10);  // best effort: a few may be lost
  assert_int_equal(c.missions_applied, 2);
  assert_int_equal(loop->mission_id(), 2);
  assert_int_equal(c.controller_errors, 0);
  assert_int_equal(v.rejected(), 0);  // the fake world sends only valid messages
  // Both consensus rounds of every period ran (the second one on its own clock).
  assert_true(c.consensus_rounds >= kRounds * (kWarmSteps + kArmedSteps) - 1);
  assert_int_equal(c.consensus_round_errors, 0);
}

void counter_sees_an_allocation(void** /*state*/) { assert_true(dfcov::test::thread_alloc::sees_an_allocation()); }

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(counter_sees_an_allocation),
      cmocka_unit_test(run_phase_never_allocates),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
