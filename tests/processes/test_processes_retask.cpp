// (d) A run-time mission change ([[retask]]): deployment, then effective coverage from 2 s, in
// both modes (tests/processes/scenarios/retask_small.toml, the reduced
// scenarios/retask_deployment_to_effective.toml). At the switch the truth follows the new task
// (nothing is covered yet: I = 0, so the covered share drops to 0), afterwards the agents work
// in the modes of effective coverage and the covered share grows; in process mode every
// dfagent has applied the second mission, and the result stays within ±0.05 of ξ/ξ0 of the
// in-process run (measured difference 0.005).
#include <cmath>
#include <set>

#include "process_test_support.hpp"
#include "dfcov_test.hpp"  // last

namespace {

constexpr double kRetaskAt_s = 2.0;

double check_switch(const std::string& dir) {
  const auto agents = dfcov::test::read_csv(dir + "/agents.csv");
  const auto metrics = dfcov::test::read_csv(dir + "/metrics.csv");
  std::set<std::string> before, after;
  for (const auto& row : agents) {
    const double t = dfcov::test::number(row, "t");
    (t < kRetaskAt_s ? before : after).insert(row.at("mode"));
  }
  // Deployment knows only coverage (and stopped, before the first tick in process mode).
  for (const std::string& m : before) assert_true(m == "coverage" || m == "stopped");
  for (const std::string& m : after) assert_true(m == "coverage" || m == "waypoint" || m == "idle");
  double covered_before = NAN, covered_at_switch = NAN, covered_end = NAN;
  for (const auto& row : metrics) {
    const double t = dfcov::test::number(row, "t");
    const double covered = dfcov::test::number(row, "covered_fraction");
    if (t < kRetaskAt_s) covered_before = covered;
    if (std::isnan(covered_at_switch) && t >= kRetaskAt_s) covered_at_switch = covered;
    covered_end = covered;
  }
  std::printf("%s: covered fraction %.4f before the switch, %.4f at it, %.4f at the end\n", dir.c_str(),
              covered_before, covered_at_switch, covered_end);
  assert_true(covered_before > 0.05);     // the uniform task is partly met by the deployment
  assert_true(covered_at_switch < 0.01);  // the effective task starts from nothing
  assert_true(covered_end > covered_at_switch + 0.2);
  return dfcov::test::read_summary(dir)["final"]["xi_norm"].get<double>();
}

double g_xi_in_process = NAN;

void retask_switches_in_process(void** /*state*/) {
  const std::string dir = dfcov::test::fresh_out_dir("retask-in");
  assert_int_equal(dfcov::test::run_dfsim(dfcov::test::scenario_path("retask_small.toml"), dir, "in-process"), 0);
  g_xi_in_process = check_switch(dir);
}

void retask_switches_in_processes(void** /*state*/) {
  const std::string dir = dfcov::test::fresh_out_dir("retask-pr");
  assert_int_equal(dfcov::test::run_dfsim(dfcov::test::scenario_path("retask_small.toml"), dir, "processes"), 0);
  const double xi = check_switch(dir);
  std::printf("final xi/xi0: processes %.4f, in-process %.4f\n", xi, g_xi_in_process);
  assert_false(std::isnan(g_xi_in_process));
  assert_true(std::fabs(xi - g_xi_in_process) <= 0.05);
  // Every agent took the second mission (dfagent's end line).
  for (const char* id : {"1", "2", "3", "4"}) {
    std::ifstream in(dir + "/agents/agent_" + id + ".log");
    std::string text, line;
    while (std::getline(in, line)) text += line + '\n';
    assert_true(text.find("missions_applied=2 ") != std::string::npos);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(retask_switches_in_process),
                                     cmocka_unit_test(retask_switches_in_processes)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
