// Process mode with ideal actuation (dfsim run --mode processes --actuation ideal): every robot
// a dfagent over DDS, no drives and no CAN, the world integrating each StepDone's command. It
// runs natively, so the thesis-sized experiments run here in full:
//  (a) effective_coverage_small against the in-process mode (the tolerances of the drive path);
//  (b) the connectivity experiment (effective_coverage_connected.toml, 600 s): the true λ2 stays
//      > 0.8 for the whole run, ξ/ξ0 ≤ 0.01 at the end, no consensus round missed;
//  (c) the obstacle experiments, static and moving (400 s): no agent ever within r_o of an
//      obstacle, no pair within r, ≥ 99 % of the reachable cells covered;
//  (d) the randomised obstacle campaign of tests/sim/test_obstacle_campaign.cpp in process mode:
//      DFCOV_PROCESS_OBSTACLE_CAMPAIGN_RUNS layouts (3) of DFCOV_PROCESS_OBSTACLE_CAMPAIGN_DURATION_S
//      (60 s), no agent within r_o, no pair
//      within r (the recorded, larger campaign: docs/obstacles.md);
//  (e) real time without drives (--realtime): every agent on its own timer, the world moving it
//      by the latest StepDone's command: realtime_small deploys within ±0.10 of in-process (as
//      the drive path's real-time test), nobody dies, no pair within r, the overruns counted.
#include <cmath>
#include <cstdlib>

#include "process_test_support.hpp"
#include "dfcov_test.hpp"  // last
#include "obstacle_layouts.hpp"

namespace {

const std::vector<std::string> kIdeal = {"--actuation", "ideal"};

double min_column(const std::vector<std::map<std::string, std::string>>& rows, const char* column) {
  double m = INFINITY;
  for (const auto& row : rows) m = std::fmin(m, dfcov::test::number(row, column));
  return m;
}

void no_agent_died(const nlohmann::json& summary) {
  assert_string_equal(summary["processes"]["actuation"].get<std::string>().c_str(), "ideal");
  for (const auto& [id, agent] : summary["processes"]["agents"].items()) {
    if (agent["dead"].get<bool>()) fail_msg("agent %s died", id.c_str());
  }
}

void ideal_processes_cover_like_in_process(void** /*state*/) {
  const std::string scenario = dfcov::test::repo_scenario_path("effective_coverage_small.toml");
  const std::string in_dir = dfcov::test::fresh_out_dir("ideal-in");
  const std::string pr_dir = dfcov::test::fresh_out_dir("ideal-pr");
  assert_int_equal(dfcov::test::run_dfsim(scenario, in_dir, "in-process"), 0);
  assert_int_equal(dfcov::test::run_dfsim(scenario, pr_dir, "processes", kIdeal), 0);
  const nlohmann::json si = dfcov::test::read_summary(in_dir);
  const nlohmann::json sp = dfcov::test::read_summary(pr_dir);
  no_agent_died(sp);
  const double xi_in = si["final"]["xi_norm"].get<double>();
  const double xi_pr = sp["final"]["xi_norm"].get<double>();
  const double cov_in = si["final"]["covered_fraction"].get<double>();
  const double cov_pr = sp["final"]["covered_fraction"].get<double>();
  std::printf("final xi/xi0: in-process %.4f, processes %.4f; covered %.4f / %.4f; real-time factor %.2f\n", xi_in,
              xi_pr, cov_in, cov_pr, sp["real_time_factor"].get<double>());
  assert_true(std::fabs(xi_in - xi_pr) <= 0.05);
  assert_true(std::fabs(cov_in - cov_pr) <= 0.10);
  assert_true(sp["processes"]["realtime_lag_max_s"].is_null());
}

void realtime_without_drives_deploys_like_in_process(void** /*state*/) {
  const std::string scenario = dfcov::test::scenario_path("realtime_small.toml");
  const std::string in_dir = dfcov::test::fresh_out_dir("ideal-rt-in");
  const std::string rt_dir = dfcov::test::fresh_out_dir("ideal-rt");
  assert_int_equal(dfcov::test::run_dfsim(scenario, in_dir, "in-process"), 0);
  assert_int_equal(dfcov::test::run_dfsim(scenario, rt_dir, "processes", {"--actuation", "ideal", "--realtime"}), 0);
  const nlohmann::json in = dfcov::test::read_summary(in_dir);
  const nlohmann::json rt = dfcov::test::read_summary(rt_dir);
  no_agent_died(rt);
  assert_int_equal(rt["steps"].get<long>(), in["steps"].get<long>());
  const double xi_in = in["final"]["xi_norm"].get<double>();
  const double xi_rt = rt["final"]["xi_norm"].get<double>();
  std::printf("final xi/xi0: in-process %.4f, real time without drives %.4f; real-time factor %.3f\n", xi_in, xi_rt,
              rt["real_time_factor"].get<double>());
  assert_true(xi_rt < 0.95);
  assert_true(std::fabs(xi_rt - xi_in) <= 0.10);
  assert_true(rt["run"]["min_pair_distance"].get<double>() >= 0.5);
  assert_int_equal(rt["run"]["max_collisions"].get<long>(), 0);
  // How far the world fell behind the wall clock is reported (a lockstep run has none).
  assert_true(rt["processes"]["realtime_lag_max_s"].is_number());
  assert_true(rt["processes"]["realtime_lag_max_s"].get<double>() >= 0.0);
  for (const auto& [id, agent] : rt["processes"]["agents"].items()) {
    assert_true(agent["loop_overruns"].is_number_integer());
    assert_true(agent["steps_done"].get<long>() > 0);  // its StepDones carried the commands
    assert_true(agent["worst_cycle_us"].get<long>() > 0);  // dfagent timed its ticks
  }
}

void connectivity_holds_over_dds_for_the_whole_run(void** /*state*/) {
  const std::string on = dfcov::test::fresh_out_dir("ideal-connected");
  assert_int_equal(dfcov::test::run_dfsim(dfcov::test::repo_scenario_path("effective_coverage_connected.toml"), on,
                                          "processes", kIdeal),
                   0);
  const nlohmann::json s = dfcov::test::read_summary(on);
  no_agent_died(s);
  const auto graph = dfcov::test::read_csv(on + "/connectivity.csv");
  const double min_lambda2 = min_column(graph, "lambda2_true");
  const double xi_norm = s["final"]["xi_norm"].get<double>();
  std::printf("connected: min true lambda2 %.4f over %zu logged steps, final xi/xi0 %.2e, closest pair %.3f m\n",
              min_lambda2, graph.size(), xi_norm, s["run"]["min_pair_distance"].get<double>());
  assert_true(graph.size() > 1000);
  assert_false(s["connectivity"]["disconnected"].get<bool>());
  // Measured 1.19–1.27 in nine runs. With the estimator's gains and rounds before 2026-12-25
  // it was 0.35–0.82 in five, and one run in five split the graph (docs/faults.md).
  assert_true(min_lambda2 > 0.8);
  assert_true(xi_norm <= 0.01);
  assert_true(s["run"]["min_pair_distance"].get<double>() > 0.5);
  for (const auto& [id, agent] : s["processes"]["agents"].items()) {
    assert_int_equal(agent["connectivity"]["rounds_missed"].get<int>(), 0);
  }
}

void obstacles_are_never_reached_over_dds(void** /*state*/) {
  for (const char* file : {"effective_coverage_obstacles.toml", "effective_coverage_moving_obstacles.toml"}) {
    const std::string out = dfcov::test::fresh_out_dir(file);
    assert_int_equal(dfcov::test::run_dfsim(dfcov::test::repo_scenario_path(file), out, "processes", kIdeal), 0);
    const nlohmann::json s = dfcov::test::read_summary(out);
    no_agent_died(s);
    const nlohmann::json& o = s["obstacles"];
    const double closest = o["min_distance"].get<double>();
    const double covered = o["final"]["covered_fraction_reachable"].get<double>();
    std::printf("%s: closest approach %.3f m (r_o %.2f m), closest pair %.3f m, reachable covered %.4f\n", file,
                closest, o["safety_m"].get<double>(), s["run"]["min_pair_distance"].get<double>(), covered);
    assert_int_equal(o["collision_agent_steps"].get<int>(), 0);
    assert_true(closest > o["safety_m"].get<double>());
    assert_true(s["run"]["min_pair_distance"].get<double>() > 0.5);
    assert_true(covered >= 0.99);
    for (const auto& [id, agent] : s["processes"]["agents"].items()) {
      assert_true(agent["scans"]["used"].get<int>() > 0);
    }
  }
}

void a_random_obstacle_campaign_over_dds_never_collides(void** /*state*/) {
  const char* runs_text = std::getenv("DFCOV_PROCESS_OBSTACLE_CAMPAIGN_RUNS");
  const int runs = runs_text != nullptr ? std::atoi(runs_text) : 3;
  const char* duration_text = std::getenv("DFCOV_PROCESS_OBSTACLE_CAMPAIGN_DURATION_S");
  const double duration_s = duration_text != nullptr ? std::atof(duration_text) : 60.0;
  const std::string base = dfcov::test::read_text_file(dfcov::test::repo_scenario_path("effective_coverage_obstacles.toml"));
  assert_false(base.empty());
  dfcov::test::Rng rng(4711);  // not the in-process campaign's seed: other layouts
  int done = 0;
  int refused = 0;
  int barrier_engaged = 0;
  double closest_m = INFINITY;
  double closest_pair_m = INFINITY;
  while (done < runs) {
    const std::string dir = dfcov::test::fresh_out_dir(("campaign-" + std::to_string(done)).c_str());
    const std::string scenario = dir + "/layout.toml";
    std::ofstream(scenario) << dfcov::test::random_layout(base, rng, duration_s);
    const int code = dfcov::test::run_dfsim(scenario, dir, "processes", kIdeal);
    if (code == 2) {  // the loader refused a start inside or too near an obstacle: draw again
      assert_true(++refused < 50 * runs);
      continue;
    }
    assert_int_equal(code, 0);
    const nlohmann::json s = dfcov::test::read_summary(dir);
    no_agent_died(s);
    const nlohmann::json& o = s["obstacles"];
    const double closest = o["min_distance"].get<double>();
    if (o["collision_agent_steps"].get<int>() != 0 || !(closest > o["safety_m"].get<double>())) {
      fail_msg("layout %d (%s) came within r_o: closest %.3f m", done, scenario.c_str(), closest);
    }
    assert_int_equal(s["run"]["max_collisions"].get<int>(), 0);
    if (closest < o["detection_m"].get<double>()) ++barrier_engaged;
    closest_m = std::fmin(closest_m, closest);
    closest_pair_m = std::fmin(closest_pair_m, s["run"]["min_pair_distance"].get<double>());
    ++done;
  }
  std::printf("process-mode campaign: %d layouts of %.0f s (%d refused and drawn again): closest approach %.3f m, "
              "closest pair %.3f m, barrier engaged in %d\n",
              runs, duration_s, refused, closest_m, closest_pair_m, barrier_engaged);
  assert_true(closest_pair_m > 0.5);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(ideal_processes_cover_like_in_process),
      cmocka_unit_test(realtime_without_drives_deploys_like_in_process),
      cmocka_unit_test(connectivity_holds_over_dds_for_the_whole_run),
      cmocka_unit_test(obstacles_are_never_reached_over_dds),
      cmocka_unit_test(a_random_obstacle_campaign_over_dds_never_collides),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
