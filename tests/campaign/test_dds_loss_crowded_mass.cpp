// A crowded start with robots with mass, in process mode under 20 % DDS loss (docs/faults.md).
// test_dds_loss_crowded covers first-order crowds only (ideal actuation refuses robots with
// mass), and test_dds_loss_drift robots with mass in a team with one close encounter. Here the
// first start of the safety campaign's seed with at least three robots with mass in a crowd of
// at most six, on a deployment task (in an effective-coverage task the estimates, and so the
// paths, differ between the modes), whose loss-free in-process run brings a pair at least 0.1 m
// closer than any two started, runs 10 s with every robot's drives emulated on its own vcan bus (torque mode for the
// robots with mass), every step logged, while Cyclone drops 20 % of the datagrams every process
// sends. A lost pose leaves a neighbour's braking guard on an older one, whose age
// widens what it must stop short of (docs/framework.md §9.1). Checked: no pair within r at any
// step or between steps, nobody dies, no controller error, no drive fault or watchdog trip, every
// agent knew the whole team at the end, a pair came at least 0.1 m closer than any two started,
// and the loss really happened (ticks on odometry). About 40 s in user-mode Linux.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "crowded_start.hpp"
#include "process_test_support.hpp"
#include "run_figures.hpp"
#include "dfcov_test.hpp"  // last

namespace {

constexpr std::uint64_t kSeed = 2027;
constexpr int kMaxAgents = 6;  // DFCOV_VCAN_COUNT in CMakeLists.txt: one bus per agent
constexpr int kMinWithMass = 3;
constexpr long kSteps = 200;   // 10 s at the campaign's 0.05 s
constexpr double kApproach_m = 0.1;

// The value of `key=` in the "dfagent N end: ..." line of an agent's log; -1 when absent.
long end_value(const std::string& out_dir, const std::string& id, const std::string& key) {
  std::ifstream in(out_dir + "/agents/agent_" + id + ".log");
  long value = -1;
  for (std::string line; std::getline(in, line);) {
    if (line.find(" end: ") == std::string::npos) continue;
    const std::size_t at = line.find(" " + key + "=");
    if (at != std::string::npos) value = std::strtol(line.c_str() + at + key.size() + 2, nullptr, 10);
  }
  return value;
}

void a_crowd_with_mass_over_lossy_dds_never_comes_within_r(void** /*state*/) {
  const std::string dir = dfcov::test::fresh_out_dir("safety-dds-mass");
  assert_false(dir.empty());
  const std::vector<std::string> duration = {"--set", "time.duration_s=10.0"};
  dfcov::campaign::CrowdedStart s;
  std::string scenario;
  double in_process_closest_m = 0.0;
  int index = 0;
  for (; index < 200; ++index) {
    s = dfcov::campaign::crowded_start(kSeed, index, dfcov::campaign::Team::mixed);
    if (s.with_mass < kMinWithMass || s.agents > kMaxAgents || s.task == "effective") continue;
    scenario = dir + "/" + s.name + ".toml";
    std::ofstream(scenario) << s.toml;
    const std::string in_out = dir + "/" + s.name + "-in";
    assert_int_equal(dfcov::test::run_dfsim(scenario, in_out, "in-process", duration), 0);
    in_process_closest_m = dfcov::campaign::read_run_figures(in_out).min_pair_m;
    if (in_process_closest_m < s.closest_start_m - kApproach_m) break;
  }
  assert_true(index < 200);
  const std::string uri = std::string("file://") + DFCOV_CAMPAIGN_DIR + "/cyclonedds-lossy-fast-repair.xml";
  assert_int_equal(setenv("CYCLONEDDS_URI", uri.c_str(), 1), 0);
  const std::string out = dir + "/" + s.name;
  assert_int_equal(dfcov::test::run_dfsim(scenario, out, "processes", duration), 0);

  const dfcov::campaign::RunFigures f = dfcov::campaign::read_run_figures(out);
  if (!f.error.empty()) fail_msg("%s", f.error.c_str());
  std::printf("start %d of seed %llu: %d agents (%d si, %d uni, %d with mass), %s; closest pair %.4f m at %.2f s, "
              "%.4f m between steps (closest start %.3f m, in-process loss-free %.4f m)\n",
              index, static_cast<unsigned long long>(kSeed), s.agents, s.single_integrators, s.unicycles, s.with_mass,
              s.task.c_str(), f.min_pair_m, f.min_pair_t_s, f.chord_min_pair_m, s.closest_start_m, in_process_closest_m);
  assert_int_equal(f.steps, kSteps);
  assert_int_equal(f.rows, kSteps + 1);
  assert_int_equal(f.dead_agents, 0);
  if (!(f.min_pair_m > dfcov::campaign::kSafetyM) || !(f.chord_min_pair_m > dfcov::campaign::kSafetyM)) {
    fail_msg("a pair came within r: %.4f m at %.2f s (%.4f m between steps; %s)", f.min_pair_m, f.min_pair_t_s,
             f.chord_min_pair_m, out.c_str());
  }
  // The guard was put to work: a pair came well inside R (the run printed 0.8745 m at 5.55 s
  // from a closest start of 1.104 m, in-process 0.9155 m).
  if (!(f.min_pair_m < s.closest_start_m - kApproach_m)) {
    fail_msg("no close encounter in process mode: closest pair %.4f m, closest start %.4f m", f.min_pair_m,
             s.closest_start_m);
  }
  assert_int_equal(f.max_collisions, 0);
  assert_int_equal(f.controller_errors, 0);

  const nlohmann::json summary = dfcov::test::read_summary(out);
  assert_true(summary.is_object());
  assert_string_equal(summary["processes"]["actuation"].get<std::string>().c_str(), "drives");
  assert_int_equal(summary["processes"]["agents"].size(), s.agents);
  long odometry_ticks = 0;
  int torque_robots = 0;
  for (const auto& [id, agent] : summary["processes"]["agents"].items()) {
    if (agent["dead"].get<bool>()) fail_msg("agent %s died under loss", id.c_str());
    assert_int_equal(agent["steps_done"].get<long>(), kSteps);
    assert_int_equal(agent["faults"].get<long>(), 0);
    assert_int_equal(agent["watchdog_trips"].get<long>(), 0);
    if (agent["torque_mode"].get<bool>()) ++torque_robots;
    const long known = end_value(out, id, "neighbours_known");
    const long odometry = end_value(out, id, "odometry_ticks");
    std::printf("agent %s: %s, neighbours known %ld, odometry ticks %ld\n", id.c_str(),
                agent["torque_mode"].get<bool>() ? "torque" : "velocity", known, odometry);
    assert_int_equal(known, s.agents - 1);
    assert_int_equal(end_value(out, id, "controller_errors"), 0);
    odometry_ticks += odometry;
  }
  assert_int_equal(torque_robots, s.with_mass);
  // 20 % of the fixes lost is about 40 ticks a robot on odometry; loss-free it is 0.
  assert_true(odometry_ticks >= 10L * s.agents);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(a_crowd_with_mass_over_lossy_dds_never_comes_within_r),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
