// (a) Deployment in process mode against the in-process mode: every robot a dfagent process,
// its drives emulated on its own vcan bus, the plant from the motors' wheel velocities.
// deployment_uniform reduced to four agents and 5 s (tests/processes/scenarios): the full
// scenario's eight agents do not join within the default 30 s under user-mode Linux.
//
// Tolerance on the final ξ/ξ0: ±0.05. Measured: see the report (the plant differs: motor lag,
// wheel limits, one period later start since the first agent tick is at t_1).
#include <cmath>

#include "process_test_support.hpp"
#include "dfcov_test.hpp"  // last

namespace {

constexpr double kXiNormTolerance = 0.05;
constexpr double kSafetyRadius_m = 0.5;

void process_mode_deploys_like_in_process(void** /*state*/) {
  const std::string scenario = dfcov::test::scenario_path("deployment_small.toml");
  const std::string in_dir = dfcov::test::fresh_out_dir("deploy-in");
  const std::string pr_dir = dfcov::test::fresh_out_dir("deploy-pr");
  assert_int_equal(dfcov::test::run_dfsim(scenario, in_dir, "in-process"), 0);
  assert_int_equal(dfcov::test::run_dfsim(scenario, pr_dir, "processes"), 0);
  const nlohmann::json in = dfcov::test::read_summary(in_dir);
  const nlohmann::json pr = dfcov::test::read_summary(pr_dir);
  assert_true(in.is_object());
  assert_true(pr.is_object());
  assert_string_equal(pr["mode"].get<std::string>().c_str(), "processes");
  assert_int_equal(pr["steps"].get<long>(), in["steps"].get<long>());

  const double xi_in = in["final"]["xi_norm"].get<double>();
  const double xi_pr = pr["final"]["xi_norm"].get<double>();
  std::printf("final xi/xi0: in-process %.4f, processes %.4f (difference %.4f)\n", xi_in, xi_pr, xi_pr - xi_in);
  // The team really deployed (ξ fell), and as far as the ideal plant's team did.
  assert_true(xi_pr < 0.95);
  assert_true(std::fabs(xi_pr - xi_in) <= kXiNormTolerance);
  // No pair ever closer than r, over every logged step.
  std::printf("min pair distance: in-process %.3f m, processes %.3f m\n", in["run"]["min_pair_distance"].get<double>(),
              pr["run"]["min_pair_distance"].get<double>());
  assert_true(pr["run"]["min_pair_distance"].get<double>() >= kSafetyRadius_m);
  assert_int_equal(pr["run"]["max_collisions"].get<long>(), 0);
  // Every agent answered every step and every drive ran without an error.
  for (const auto& [id, agent] : pr["processes"]["agents"].items()) {
    assert_false(agent["dead"].get<bool>());
    assert_int_equal(agent["steps_done"].get<long>(), pr["steps"].get<long>());
    assert_true(agent["peak_rss_kb"].get<long>() > 0);
    for (const auto& drive : agent["drives"]) assert_int_equal(drive["axis_error"].get<long>(), 0);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(process_mode_deploys_like_in_process)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
