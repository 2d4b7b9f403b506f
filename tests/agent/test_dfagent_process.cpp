// The real dfagent binary against a tiny lockstep simulator played by this test (docs/processes.md):
// one dfagent (id 1, ideal actuation) and one fake peer (id 2) whose pose and descriptor the
// test publishes. 100 steps. Checked: every StepDone answered in order; the agent's pose moves
// under coverage descent (uniform deployment); a NaN pose of the peer and a pose of an unknown
// agent (id 99, no descriptor) are dropped and counted (AgentStatus.rejected_samples and the
// exit line); the motion-capture fix of step 1 is taken as the pose; a second Mission with a
// higher mission_id (effective coverage) is applied without a restart, which makes the agent
// start broadcasting coverage samples; a fix stamped far in the future does not block the
// true fix after it, and a SimClock that jumps far ahead is ignored (lockstep goes on);
// SIGTERM ends it with exit status 0.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "agent_test_support.hpp"
#include "child_process.hpp"
#include "dds_test_support.hpp"
#include "dfcov/dds/dds_link.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

#ifndef DFAGENT_PATH
#error "DFAGENT_PATH must name the dfagent binary"
#endif

namespace {

using dfcov::Status;
using dfcov::dds::DdsLink;
using dfcov::dds::LinkConfig;
using dfcov::dds::Topic;
using dfcov::dds::topic_mask;

constexpr double kPeriod_s = 0.05;
constexpr std::uint64_t kSteps = 100;
constexpr std::uint64_t kNanStep = 20;
constexpr std::uint64_t kUnknownFirstStep = 30;
constexpr std::uint64_t kUnknownLastStep = 34;
constexpr std::uint64_t kSecondMissionStep = 60;
// Hostile single samples that must not switch an input off for good: a fix stamped far in
// the future just before a true one, and a SimClock that jumps far ahead of the world's.
constexpr std::uint64_t kFutureFixStep = 40;
constexpr std::uint64_t kJumpingClockStep = 45;

// What the simulator has seen of agent 1.
struct Seen {
  std::uint64_t last_step_done = 0;
  bool step_done_out_of_order = false;
  std::vector<dfcov_msg_AgentPose> poses;
  dfcov_msg_AgentStatus status{};
  bool has_status = false;
  std::uint64_t samples = 0;
  std::uint64_t tiles = 0;
};

void drain(DdsLink& sim, Seen& seen) {
  dfcov_msg_StepDone done{};
  while (sim.take(done)) {
    if (done.agent_id != 1) continue;
    if (done.step < seen.last_step_done) seen.step_done_out_of_order = true;
    // Each step is waited for before the next, so anything but the same or the next is wrong.
    if (done.step > seen.last_step_done + 1) seen.step_done_out_of_order = true;
    seen.last_step_done = done.step;
  }
  dfcov_msg_AgentPose pose{};
  while (sim.take(pose)) {
    if (pose.agent_id == 1) seen.poses.push_back(pose);
  }
  dfcov_msg_AgentStatus status{};
  while (sim.take(status)) {
    if (status.agent_id != 1) continue;
    seen.status = status;
    seen.has_status = true;
  }
  dfcov_msg_CoverageSample sample{};
  while (sim.take(sample)) seen.samples += sample.source_id == 1;
  dfcov_msg_CoverageTile tile{};
  while (sim.take(tile)) seen.tiles += tile.source_id == 1;
}

dfcov_msg_AgentPose peer_pose(std::uint16_t id, double t_s) {
  dfcov_msg_AgentPose p{};
  p.agent_id = id;
  p.time_s = t_s;
  p.x_m = 8.0;
  p.y_m = 8.0;
  p.theta_rad = 0.0;
  p.mode = 0;
  return p;
}

std::uint64_t counter_in(const std::string& output, const std::string& name) {
  const std::size_t at = output.find(" " + name + "=");
  if (at == std::string::npos) return 0;
  return std::stoull(output.substr(at + name.size() + 2));
}

void dfagent_runs_lockstep(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  const std::string dir = "/tmp/dfagent_test_" + std::to_string(getpid());
  const std::string config = dir + "_agent_1.toml";
  const std::string log = dir + "_agent_1.log";
  {
    std::ofstream out(config);
    out << dfcov::test::agent_file_text(1, domain, 0.0, 0.0);
  }

  // The simulator and the peer (id 2) share one participant; an unknown agent (id 99) has its own.
  auto sim = std::make_unique<DdsLink>();
  LinkConfig sim_config;
  sim_config.agent_id = 2;
  sim_config.domain_id = domain;
  sim_config.publishes = topic_mask(Topic::agent_pose, Topic::agent_descriptor, Topic::mission, Topic::sim_clock,
                                    Topic::mocap_pose);
  sim_config.subscribes = topic_mask(Topic::step_done, Topic::agent_pose, Topic::agent_status,
                                     Topic::coverage_sample, Topic::coverage_tile);
  sim_config.own_sensor_data_only = false;
  (void)sim_config.add_sensor_target(1);  // the agent under test
  assert_int_equal(static_cast<int>(sim->start(sim_config)), static_cast<int>(Status::ok));
  auto stranger = std::make_unique<DdsLink>();
  LinkConfig stranger_config;
  stranger_config.agent_id = 99;
  stranger_config.domain_id = domain;
  stranger_config.publishes = topic_mask(Topic::agent_pose);
  assert_int_equal(static_cast<int>(stranger->start(stranger_config)), static_cast<int>(Status::ok));

  // 0. Join: mission and the peer's descriptor first (transient-local), then the agent.
  assert_int_equal(static_cast<int>(sim->publish(dfcov::test::mission_msg(1, 0))), 0);
  assert_int_equal(static_cast<int>(sim->publish(dfcov::test::peer_descriptor(2))), 0);
  dfcov::test::ChildProcess agent({DFAGENT_PATH, "--config", config}, log);
  assert_true(agent.started());
  Seen seen;
  bool ready = false;
  const bool joined = dfcov::test::wait_until([&] { return ready; }, [&] {
    dfcov_msg_StepDone done{};
    while (sim->take(done)) ready = ready || (done.agent_id == 1 && done.step == 0);
  });
  if (!joined) std::printf("agent output:\n%s\n", agent.output().c_str());
  assert_true(joined);

  std::uint64_t samples_before_second_mission = 0;
  for (std::uint64_t k = 1; k <= kSteps; ++k) {
    const double t_s = static_cast<double>(k) * kPeriod_s;
    if (k == kSecondMissionStep) {
      samples_before_second_mission = seen.samples;
      assert_int_equal(static_cast<int>(sim->publish(dfcov::test::mission_msg(2, 3))), 0);
    }
    dfcov_msg_AgentPose peer = peer_pose(2, t_s);
    if (k == kNanStep) peer.x_m = std::nan("");
    assert_int_equal(static_cast<int>(sim->publish(peer)), 0);
    if (k >= kUnknownFirstStep && k <= kUnknownLastStep) {
      assert_int_equal(static_cast<int>(stranger->publish(peer_pose(99, t_s))), 0);
    }
    if (k == 1 || k == kFutureFixStep + 1) {
      dfcov_msg_MocapPose fix{};
      fix.agent_id = 1;
      fix.time_s = t_s;
      fix.x_m = k == 1 ? 2.0 : 7.0;
      fix.y_m = k == 1 ? 2.5 : 8.0;
      assert_int_equal(static_cast<int>(sim->publish(fix)), 0);
    }
    if (k == kFutureFixStep) {
      dfcov_msg_MocapPose future{};
      future.agent_id = 1;
      future.time_s = t_s + 1000.0;
      future.x_m = 50.0;
      future.y_m = 50.0;
      assert_int_equal(static_cast<int>(sim->publish(future)), 0);
    }
    if (k == kJumpingClockStep) {
      dfcov_msg_SimClock jump{};
      jump.step = 1'000'000'000'000ULL;
      jump.time_s = static_cast<double>(jump.step) * kPeriod_s;
      jump.period_s = kPeriod_s;
      assert_int_equal(static_cast<int>(sim->publish(jump)), 0);
      std::this_thread::sleep_for(std::chrono::milliseconds(30));  // taken (and ignored) before the true one
    }
    // Give the best-effort pose and fix their head start over the reliable clock (loopback).
    std::this_thread::sleep_for(std::chrono::milliseconds(
        k == kNanStep || k == 1 || k == kUnknownFirstStep || k == kFutureFixStep || k == kFutureFixStep + 1 ? 30 : 3));
    dfcov_msg_SimClock clock{};
    clock.step = k;
    clock.time_s = t_s;
    clock.period_s = kPeriod_s;
    assert_int_equal(static_cast<int>(sim->publish(clock)), 0);
    const bool answered =
        dfcov::test::wait_until([&] { return seen.last_step_done >= k; }, [&] { drain(*sim, seen); }, 0.0005);
    if (!answered) std::printf("no StepDone{%llu}; agent output:\n%s\n", static_cast<unsigned long long>(k),
                               agent.output().c_str());
    assert_true(answered);
    assert_int_equal(seen.last_step_done, k);
  }
  // The last pose and status may still be in flight (they go out just before StepDone).
  (void)dfcov::test::wait_until([&] { return !seen.poses.empty() && seen.poses.back().time_s >= kSteps * kPeriod_s - 1e-9; },
                                [&] { drain(*sim, seen); });
  drain(*sim, seen);

  agent.signal(SIGTERM);
  const int exit_status = agent.wait();
  const std::string output = agent.output();
  std::printf("%s", output.c_str());
  sim->stop();
  stranger->stop();
  std::remove(config.c_str());
  std::remove(log.c_str());

  assert_int_equal(exit_status, 0);
  assert_false(seen.step_done_out_of_order);
  // Poses: the fix of step 1, then coverage descent away from it.
  assert_true(seen.poses.size() >= kSteps / 2);
  const dfcov_msg_AgentPose& first = seen.poses.front();
  const dfcov_msg_AgentPose& last = seen.poses.back();
  std::printf("first pose t=%.3f (%.3f, %.3f), last t=%.3f (%.3f, %.3f), samples %llu (before mission 2: %llu)\n",
              first.time_s, first.x_m, first.y_m, last.time_s, last.x_m, last.y_m,
              static_cast<unsigned long long>(seen.samples),
              static_cast<unsigned long long>(samples_before_second_mission));
  for (std::size_t i = 0; i < seen.poses.size(); i += 10) {
    std::printf("pose t=%.2f (%.3f, %.3f, %.3f) mode %u\n", seen.poses[i].time_s, seen.poses[i].x_m, seen.poses[i].y_m,
                seen.poses[i].theta_rad, seen.poses[i].mode);
  }
  if (first.time_s < 1.5 * kPeriod_s) {
    assert_true(std::fabs(first.x_m - 2.0) < 1e-9 && std::fabs(first.y_m - 2.5) < 1e-9);
  }
  // The true fix after the future one was taken: the pose of that step is where it says.
  bool after_future_fix = false;
  for (const dfcov_msg_AgentPose& p : seen.poses) {
    if (std::fabs(p.time_s - (kFutureFixStep + 1) * kPeriod_s) > 1e-9) continue;
    after_future_fix = std::fabs(p.x_m - 7.0) < 1e-9 && std::fabs(p.y_m - 8.0) < 1e-9;
  }
  assert_true(after_future_fix);
  assert_true(counter_in(output, "future") >= 1);
  assert_true(counter_in(output, "clock_ignored") >= 1);  // the jumping clock: ignored, lockstep went on
  // Mission 1 (uniform deployment): coverage mode all along, away from the map's corner.
  const dfcov_msg_AgentPose* before_second = &first;
  bool mode_changed_after_second = false;
  for (const dfcov_msg_AgentPose& p : seen.poses) {
    const double step = p.time_s / kPeriod_s;
    if (step < kSecondMissionStep - 0.5) {
      assert_int_equal(p.mode, 0);
      before_second = &p;
    } else if (step > kSecondMissionStep + 0.5) {
      mode_changed_after_second = mode_changed_after_second || p.mode != 0;
    }
  }
  assert_true(before_second->x_m - first.x_m > 0.1);
  assert_true(before_second->y_m - first.y_m > 0.0);
  assert_true(std::hypot(last.x_m - before_second->x_m, last.y_m - before_second->y_m) > 0.0);
  for (const dfcov_msg_AgentPose& p : seen.poses) assert_true(std::isfinite(p.x_m) && std::isfinite(p.y_m));
  // Rejections: the NaN pose and at least one of the unknown agent's (best effort may lose some).
  assert_true(seen.has_status);
  assert_true(seen.status.rejected_samples >= 2);
  assert_int_equal(seen.status.controller_errors, 0);
  assert_true(counter_in(output, "not_finite") >= 1);
  assert_true(counter_in(output, "unknown_id") >= 1);
  // The second mission: applied at run time; effective coverage makes the agent broadcast samples.
  assert_int_equal(counter_in(output, "missions_applied"), 2);
  assert_int_equal(samples_before_second_mission, 0);
  assert_true(seen.samples > 0);
  assert_true(mode_changed_after_second);  // effective coverage: the switching policy acts
  assert_true(seen.tiles > 0);
  assert_int_equal(counter_in(output, "last_step"), kSteps);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_teardown(dfagent_runs_lockstep, dfcov::test::kill_all_children),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
