// The operator's EStop against the real dfagent (lockstep, ideal actuation): the command the
// agent reports in each StepDone is what its base is told. Checked: an EStop for another robot
// changes nothing; one for this robot stops it from the step it arrives and holds it (the
// fault bit in AgentStatus, the mode "stopped"); an EStop for every robot keeps it stopped
// when its own is released; it drives again only once both are released. And dfestop, the
// operator's program, is what sends them.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "agent_test_support.hpp"
#include "child_process.hpp"
#include "dds_test_support.hpp"
#include "dfcov/agent/fault_bits.hpp"
#include "dfcov/dds/dds_link.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Status;
using dfcov::dds::DdsLink;
using dfcov::dds::LinkConfig;
using dfcov::dds::Topic;
using dfcov::dds::topic_mask;

constexpr double kPeriod_s = 0.05;
constexpr std::uint64_t kSteps = 600;  // a bound; the actions end the run

// One operator action: dfestop started at `start_step`, then the clock goes on (the agent
// only confirms by ticking) until dfestop has exited.
struct Action {
  const char* args;
  std::uint64_t start_step;
  std::uint64_t exit_step = 0;  // the step after which dfestop had exited
  int exit_status = -1;
};

struct StepSeen {
  double speed = -1.0;  // |forward| + |turn| of the step's command; -1: no StepDone seen
  std::uint32_t faults = 0;
  bool has_status = false;
};

void an_estop_holds_the_robot_until_released(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  const std::string dir = "/tmp/dfagent_estop_" + std::to_string(getpid());
  const std::string config = dir + "_agent_1.toml";
  const std::string log = dir + "_agent_1.log";
  std::ofstream(config) << dfcov::test::agent_file_text(1, domain, 0.0, 0.0);

  auto sim = std::make_unique<DdsLink>();
  LinkConfig sim_config;
  sim_config.agent_id = 2;
  sim_config.domain_id = domain;
  sim_config.publishes = topic_mask(Topic::mission, Topic::sim_clock);
  sim_config.subscribes = topic_mask(Topic::step_done, Topic::agent_status);
  assert_int_equal(static_cast<int>(sim->start(sim_config)), static_cast<int>(Status::ok));
  assert_int_equal(static_cast<int>(sim->publish(dfcov::test::mission_msg(1, 0))), 0);
  dfcov::test::ChildProcess agent({DFAGENT_PATH, "--config", config}, log);
  assert_true(agent.started());

  std::map<std::uint64_t, StepSeen> seen;
  std::uint64_t last_done = 0;
  std::uint64_t last_status_step = 0;
  bool ready = false;
  auto drain = [&] {
    dfcov_msg_StepDone done{};
    while (sim->take(done)) {
      if (done.agent_id != 1) continue;
      ready = true;
      last_done = std::max<std::uint64_t>(last_done, done.step);
      seen[done.step].speed = std::fabs(done.command_forward_mps) + std::fabs(done.command_turn_radps);
    }
    dfcov_msg_AgentStatus status{};
    while (sim->take(status)) {
      const auto step = static_cast<std::uint64_t>(std::llround(status.time_s / kPeriod_s));
      seen[step].faults = status.faults;
      seen[step].has_status = true;
      last_status_step = std::max(last_status_step, step);
    }
  };
  assert_true(dfcov::test::wait_until([&] { return ready; }, drain));

  // Another robot's stop (nobody confirms it: exit 1 after its timeout), ours, everybody's,
  // ours released (not confirmed: everybody's still holds it), everybody's released.
  Action actions[] = {{"--robot 5 --timeout-s 0.5", 10},
                      {"--robot 1", 0},
                      {"--all", 0},
                      {"--robot 1 --release --timeout-s 1", 0},
                      {"--all --release", 0}};
  std::uint64_t k = 0;
  for (Action& action : actions) {
    if (action.start_step == 0) action.start_step = k + 10;
    while (k + 1 < action.start_step) {
      ++k;
      assert_int_equal(static_cast<int>(sim->publish(dfcov_msg_SimClock{0, k, k * kPeriod_s, kPeriod_s, 0, 0})), 0);
      assert_true(dfcov::test::wait_until([&] { return last_done >= k; }, drain, 0.0005));
    }
    const std::string who = action.args;
    std::vector<std::string> argv = {DFESTOP_PATH, "--domain-id", std::to_string(domain)};
    for (std::size_t at = 0; at < who.size();) {
      const std::size_t space = who.find(' ', at);
      argv.push_back(who.substr(at, space == std::string::npos ? std::string::npos : space - at));
      at = space == std::string::npos ? who.size() : space + 1;
    }
    dfcov::test::ChildProcess estop(argv, dir + "_estop.log");
    assert_true(estop.started());
    while (!estop.exited(action.exit_status)) {
      ++k;
      assert_true(k < kSteps);
      assert_int_equal(static_cast<int>(sim->publish(dfcov_msg_SimClock{0, k, k * kPeriod_s, kPeriod_s, 0, 0})), 0);
      assert_true(dfcov::test::wait_until([&] { return last_done >= k; }, drain, 0.0005));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the agent's pace: a robot's, not a test's
    }
    action.exit_step = k;
    std::printf("dfestop %s: exit %d after step %llu (started before step %llu): %s", action.args, action.exit_status,
                static_cast<unsigned long long>(k), static_cast<unsigned long long>(action.start_step),
                estop.output().c_str());
  }
  // The last repeat of the status (every 0.25 s: five steps) before the agent is stopped.
  (void)dfcov::test::wait_until([&] { return last_status_step + 5 >= k; }, drain);
  agent.signal(SIGTERM);
  assert_int_equal(agent.wait(), 0);
  const std::string output = agent.output();
  sim->stop();
  std::remove(config.c_str());
  std::remove(log.c_str());
  std::remove((dir + "_estop.log").c_str());

  // Nobody confirms another robot's stop, nor the release of ours while everybody's holds.
  assert_int_equal(actions[0].exit_status, 1);
  assert_int_equal(actions[1].exit_status, 0);
  assert_int_equal(actions[2].exit_status, 0);
  assert_int_equal(actions[3].exit_status, 1);
  assert_int_equal(actions[4].exit_status, 0);
  // The held steps: from the first status with the fault bit to the step before the first
  // status without it after that (a status goes out on every change of its faults, and between
  // changes only now and then); the robot never moves there, they lie between our stop and the
  // release of everybody's, and ours released alone did not end it.
  std::uint64_t first_held = 0;
  std::uint64_t last_held = 0;
  for (const auto& [step, s] : seen) {
    if (!s.has_status) continue;
    const bool held = (s.faults & dfcov::agent::kFaultEStop) != 0;
    if (held && first_held == 0) first_held = step;
    if (!held && first_held != 0 && last_held == 0) last_held = step - 1;
  }
  std::printf("held from step %llu to %llu; exit line: %s\n", static_cast<unsigned long long>(first_held),
              static_cast<unsigned long long>(last_held), output.c_str());
  assert_true(first_held >= actions[1].start_step && first_held <= actions[1].exit_step);
  assert_true(last_held >= actions[3].exit_step && last_held < actions[4].exit_step);
  int moving_held = 0;
  int moving_free = 0;
  int free_steps = 0;
  for (std::uint64_t step = 2; step <= k; ++step) {
    const StepSeen& s = seen[step];
    if (step >= first_held && step <= last_held) {
      if (s.speed != 0.0) ++moving_held;
      if (s.has_status) assert_true((s.faults & dfcov::agent::kFaultEStop) != 0);
    } else {
      ++free_steps;
      if (s.speed > 1e-6) ++moving_free;
    }
  }
  std::printf("moving while held: %d; moving free: %d of %d\n", moving_held, moving_free, free_steps);
  assert_int_equal(moving_held, 0);
  assert_true(moving_free >= free_steps - 2);  // the other robot's stop changed nothing
  assert_true(output.find(" estop_ticks=" + std::to_string(last_held - first_held + 1)) != std::string::npos);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(an_estop_holds_the_robot_until_released)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
