// The thesis effective-coverage experiment (§2.1, docs/framework.md §11), fully decentralised:
// each agent covers from its own estimate, switches by itself, and hears its neighbours only
// through the simulated radio.
#include <cmath>
#include <cstring>

#include "sim_test_support.hpp"
#include "dfcov_test.hpp"

namespace {

using dfcov::sim::RunLog;
using dfcov::sim::Scenario;

double xi_norm_at(const RunLog& log, double t_s) {
  for (const auto& row : log.metrics) {
    if (std::fabs(row.t_s - t_s) < 1e-9) return row.xi_norm;
  }
  fail_msg("no metrics row at t = %.2f", t_s);
  return 0.0;
}

void check_run(const Scenario& s, const RunLog& log, const char* label) {
  const double r = s.agents.front().config.radii.safety_m;
  for (const auto& row : log.metrics) {
    if (!(row.truth.min_pair_distance_m > r)) fail_msg("%s: pair at %.4f m at t = %.1f", label, row.truth.min_pair_distance_m, row.t_s);
  }
  const double final_norm = xi_norm_at(log, 400.0);
  if (!(final_norm <= 0.01)) fail_msg("%s: xi/xi0 = %.4f at t = 400 s (> 0.01)", label, final_norm);
  // Every agent ends idle or covering, and no agent's estimate ever exceeded the truth
  // (beyond summation rounding: 1e-9 of C*).
  const std::size_t n = s.agents.size();
  for (std::size_t k = log.agents.size() - n; k < log.agents.size(); ++k) {
    const std::string& mode = log.agents[k].mode;
    if (mode != "idle" && mode != "coverage") fail_msg("%s: agent %u ends in mode %s", label, log.agents[k].id, mode.c_str());
  }
  if (log.estimate_max_excess > 1e-9) fail_msg("%s: an estimate exceeded the truth by %.3g", label, log.estimate_max_excess);
  for (std::int64_t errors : log.controller_errors) assert_int_equal(errors, 0);
}

void unlimited_range(void** /*state*/) {
  const Scenario s = dfcov::test::load_shipped("effective_coverage.toml");
  const RunLog log = dfcov::test::run_or_die(s);
  check_run(s, log, "unlimited");
  print_message("unlimited: xi/xi0 = %.4f %.4f %.4f %.4f at 0.5, 25, 250, 400 s\n", xi_norm_at(log, 0.5),
                xi_norm_at(log, 25.0), xi_norm_at(log, 250.0), xi_norm_at(log, 400.0));
}

void finite_range_30m(void** /*state*/) {
  Scenario s = dfcov::test::load_shipped("effective_coverage.toml");
  s.comms.range_m = 30.0;
  const RunLog log = dfcov::test::run_or_die(s);
  check_run(s, log, "R_com = 30 m");
  assert_true(log.messages_out_of_range > 0);  // the range really cut links
  print_message("R_com 30: xi/xi0 = %.4f %.4f %.4f %.4f at 0.5, 25, 250, 400 s\n", xi_norm_at(log, 0.5),
                xi_norm_at(log, 25.0), xi_norm_at(log, 250.0), xi_norm_at(log, 400.0));
}

// Delay and loss make the estimates worse, never larger than the truth.
void delay_and_loss_never_overestimate(void** /*state*/) {
  Scenario s = dfcov::test::load_shipped("effective_coverage.toml");
  s.comms.range_m = 30.0;
  s.comms.delay_s = 0.2;
  s.comms.loss_probability = 0.2;
  s.duration_s = 100.0;
  s.task_map_times_s.clear();
  const RunLog log = dfcov::test::run_or_die(s);
  assert_true(log.messages_lost > 0);
  if (log.estimate_max_excess > 1e-9) fail_msg("an estimate exceeded the truth by %.3g", log.estimate_max_excess);
  const double r = s.agents.front().config.radii.safety_m;
  for (const auto& row : log.metrics) assert_true(row.truth.min_pair_distance_m > r);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(unlimited_range),
      cmocka_unit_test(finite_range_30m),
      cmocka_unit_test(delay_and_loss_never_overestimate),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
