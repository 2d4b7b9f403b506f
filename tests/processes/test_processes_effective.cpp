// (b) Effective coverage in process mode against the in-process mode. effective_coverage
// reduced (scenarios/effective_coverage_small.toml: a 24 m square, three agents, 16 s)
// so that it runs in about 20 s under user-mode Linux; the full scenario (5 agents, 400 s)
// takes about 10 minutes there, which is the demo's job (scripts/demo.sh, docs/benchmarks.md).
//
// Tolerances: the covered share at 5, 10 and 16 s within ±0.10 and the final ξ/ξ0 within ±0.05
// of the in-process run (measured: see the report).
#include <cmath>

#include "process_test_support.hpp"
#include "dfcov_test.hpp"  // last

namespace {

constexpr double kCoveredTolerance = 0.10;
constexpr double kXiNormTolerance = 0.05;

double covered_at(const std::vector<std::map<std::string, std::string>>& metrics, double t_s) {
  for (const auto& row : metrics) {
    if (std::fabs(dfcov::test::number(row, "t") - t_s) < 1e-6) return dfcov::test::number(row, "covered_fraction");
  }
  return NAN;
}

void process_mode_covers_like_in_process(void** /*state*/) {
  const std::string scenario = dfcov::test::repo_scenario_path("effective_coverage_small.toml");
  const std::string in_dir = dfcov::test::fresh_out_dir("effective-in");
  const std::string pr_dir = dfcov::test::fresh_out_dir("effective-pr");
  assert_int_equal(dfcov::test::run_dfsim(scenario, in_dir, "in-process"), 0);
  assert_int_equal(dfcov::test::run_dfsim(scenario, pr_dir, "processes"), 0);
  const auto in = dfcov::test::read_csv(in_dir + "/metrics.csv");
  const auto pr = dfcov::test::read_csv(pr_dir + "/metrics.csv");
  for (double t : {5.0, 10.0, 16.0}) {
    const double a = covered_at(in, t);
    const double b = covered_at(pr, t);
    std::printf("covered fraction at %4.1f s: in-process %.4f, processes %.4f\n", t, a, b);
    assert_false(std::isnan(a) || std::isnan(b));
    assert_true(std::fabs(a - b) <= kCoveredTolerance);
  }
  const nlohmann::json si = dfcov::test::read_summary(in_dir);
  const nlohmann::json sp = dfcov::test::read_summary(pr_dir);
  const double xi_in = si["final"]["xi_norm"].get<double>();
  const double xi_pr = sp["final"]["xi_norm"].get<double>();
  std::printf("final xi/xi0: in-process %.4f, processes %.4f; real-time factor %.4f\n", xi_in, xi_pr,
              sp["real_time_factor"].get<double>());
  assert_true(std::fabs(xi_in - xi_pr) <= kXiNormTolerance);
  assert_true(sp["final"]["covered_fraction"].get<double>() > 0.9);
  for (const auto& [id, agent] : sp["processes"]["agents"].items()) assert_false(agent["dead"].get<bool>());
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(process_mode_covers_like_in_process)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
