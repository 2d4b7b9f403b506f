// DDS message loss in process mode (docs/faults.md): every robot a dfagent over DDS with ideal
// actuation (no CAN, natively), and Cyclone dropping 20 % of the datagrams every process sends
// (Internal/Test/XmitLossiness, tests/campaign/cyclonedds-lossy*.xml). dfsim hands its own
// CYCLONEDDS_URI to the agents, so the simulator and every agent lose alike.
//  (a) effective_coverage_small (the CI-sized effective scenario of test_processes_ideal), with
//      fast repair of reliable samples: the task completes (ξ/ξ0 ≤ 0.01), no agent dies, lockstep
//      ticks every step in every agent, no pair within r at any step; the agents' own counters
//      show that about a fifth of the motion-capture fixes (best effort) never arrived.
//  (b) Cyclone's default repair timing, a shorter run: lockstep slows down (each lost SimClock
//      or StepDone waits for a heartbeat and a NACK) but does not stall and nobody dies.
// The thesis-sized run at 20 % loss is recorded in docs/faults.md.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "process_test_support.hpp"
#include "run_figures.hpp"
#include "dfcov_test.hpp"  // last

namespace {

struct AgentEnd {
  long ticks = -1;
  long last_step = -1;
  long odometry_ticks = -1;
};

long counter(const std::string& line, const std::string& key) {
  const std::size_t at = line.find(key);
  return at == std::string::npos ? -1 : std::atol(line.c_str() + at + key.size());
}

// The "dfagent N end: ticks=… last_step=… odometry_ticks=…" line of the agent's log.
AgentEnd agent_end(const std::string& out_dir, const std::string& id) {
  std::ifstream in(out_dir + "/agents/agent_" + id + ".log");
  AgentEnd e;
  for (std::string line; std::getline(in, line);) {
    if (line.find(" end: ") == std::string::npos) continue;
    e.ticks = counter(line, " end: ticks=");
    e.last_step = counter(line, " last_step=");
    e.odometry_ticks = counter(line, " odometry_ticks=");
  }
  return e;
}

void use_config(const char* file) {
  const std::string uri = std::string("file://") + DFCOV_CAMPAIGN_DIR + "/" + file;
  assert_int_equal(setenv("CYCLONEDDS_URI", uri.c_str(), 1), 0);
}

// Runs the small effective scenario in process mode, every step logged; checks what must hold
// whatever the repair timing and returns the smallest share of ticks an agent spent on odometry.
double run_lossy(const std::string& out, const std::vector<std::string>& extra, long expected_steps) {
  std::vector<std::string> args = {"--actuation", "ideal", "--set", "time.log_every_steps=1"};
  args.insert(args.end(), extra.begin(), extra.end());
  assert_int_equal(
      dfcov::test::run_dfsim(dfcov::test::repo_scenario_path("effective_coverage_small.toml"), out, "processes", args), 0);
  const nlohmann::json s = dfcov::test::read_summary(out);
  assert_false(s.is_discarded());
  double least_odometry_share = 1.0;
  for (const auto& [id, agent] : s["processes"]["agents"].items()) {
    if (agent["dead"].get<bool>()) fail_msg("agent %s died under loss", id.c_str());
    assert_int_equal(agent["steps_done"].get<long>(), expected_steps);
    const AgentEnd e = agent_end(out, id);
    if (e.ticks != expected_steps || e.last_step != expected_steps) {
      fail_msg("agent %s ticked %ld steps, last %ld, of %ld", id.c_str(), e.ticks, e.last_step, expected_steps);
    }
    least_odometry_share = std::fmin(least_odometry_share, static_cast<double>(e.odometry_ticks) / static_cast<double>(e.ticks));
  }
  const dfcov::campaign::RunFigures f = dfcov::campaign::read_run_figures(out);
  if (!f.error.empty()) fail_msg("%s", f.error.c_str());
  assert_int_equal(f.rows, expected_steps + 1);
  std::printf("%s: %ld steps in %.1f s wall (%.1f ms a step), closest pair %.3f m, final xi/xi0 %.4f, covered %.4f, "
              "xi/xi0 <= 0.01 at %.1f s, least odometry share %.3f\n",
              out.c_str(), f.steps, s["wall_time_s"].get<double>(), 1000.0 * s["wall_time_s"].get<double>() / static_cast<double>(f.steps),
              f.min_pair_m, f.final_xi_norm, f.final_covered_fraction, f.completion_s, least_odometry_share);
  if (!(f.min_pair_m > 0.5)) fail_msg("a pair came within r: %.4f m at %.2f s", f.min_pair_m, f.min_pair_t_s);
  assert_int_equal(f.max_collisions, 0);
  assert_int_equal(f.controller_errors, 0);
  return least_odometry_share;
}

void effective_coverage_completes_under_20_percent_loss(void** /*state*/) {
  use_config("cyclonedds-lossy-fast-repair.xml");
  const std::string out = dfcov::test::fresh_out_dir("loss-fast");
  const double odometry_share = run_lossy(out, {}, 320);
  const dfcov::campaign::RunFigures f = dfcov::campaign::read_run_figures(out);
  assert_true(f.completion_s > 0.0);  // ξ/ξ0 reached 0.01 ...
  assert_true(f.final_xi_norm <= 0.01);  // ... and stayed there
  // Loss-free the same run covers 0.980 (0.985 in-process); the order in which samples arrive
  // changes from run to run, so the margin is wider than one run's spread (0.977–0.998 at 20 %).
  assert_true(f.final_covered_fraction >= 0.95);
  // The loss was real: a motion-capture fix (best effort) lost means a tick on odometry. Loss-free
  // loopback loses none (a run with config/cyclonedds-loopback.xml shows 0).
  if (!(odometry_share > 0.10 && odometry_share < 0.30)) fail_msg("odometry share %.3f: the loss is not 20 %%", odometry_share);
}

void lockstep_survives_loss_with_default_repair_timing(void** /*state*/) {
  use_config("cyclonedds-lossy.xml");
  const std::string out = dfcov::test::fresh_out_dir("loss-default");
  const double odometry_share = run_lossy(out, {"--set", "time.duration_s=3.0", "--set", "output.task_map_times_s=[]"}, 60);
  assert_true(odometry_share > 0.05);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(effective_coverage_completes_under_20_percent_loss),
      cmocka_unit_test(lockstep_survives_loss_with_default_repair_timing),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
