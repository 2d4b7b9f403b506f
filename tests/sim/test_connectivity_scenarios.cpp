// Connectivity preservation on the thesis' effective-coverage experiment (docs/framework.md §12,
// docs/coverage-tasks.md): the same team, clustered in the south-west corner with a 30 m radio,
// run without and with connectivity control. Without it the true graph breaks within seconds;
// with it the true λ2 stays above 0 at every logged step (every 0.5 s) while the task still
// completes, no pair comes closer than r, and the agents' estimates follow the true λ2.
#include <cmath>

#include "dfcov/controller/connect/connectivity_params.hpp"
#include "sim_test_support.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

// The shipped scenarios keep the default gains: the estimate is faithful below k1/k2.
constexpr double kFaithfulBelow = dfcov::ctrl::ConnectivityParams{}.k1 / dfcov::ctrl::ConnectivityParams{}.k2;

using dfcov::test::load_shipped;
using dfcov::test::run_or_die;

// The first logged time at which ξ/ξ0 ≤ level (+inf if never).
double time_to_reach(const dfcov::sim::RunLog& log, double level) {
  for (const auto& row : log.metrics) {
    if (row.xi_norm <= level) return row.t_s;
  }
  return INFINITY;
}

void without_control_the_graph_breaks(void** /*state*/) {
  const dfcov::sim::RunLog log = run_or_die(load_shipped("effective_coverage_unconnected.toml"));
  assert_true(!log.connectivity.empty());
  double first_break_s = INFINITY;
  for (const auto& row : log.connectivity) {
    if (row.truth.lambda2 < 1e-9) {
      first_break_s = row.t_s;
      break;
    }
  }
  print_message("unconnected: graph first broken at %.1f s; xi/xi0 <= 0.01 at %.1f s\n", first_break_s,
                time_to_reach(log, 0.01));
  assert_true(first_break_s < 30.0);  // measured: 12 s
  assert_true(log.metrics.back().xi_norm <= 0.01);
}

void with_control_the_graph_holds_and_the_task_completes(void** /*state*/) {
  const dfcov::sim::RunLog log = run_or_die(load_shipped("effective_coverage_connected.toml"));
  assert_true(log.connectivity.size() > 1000);
  double min_lambda2 = INFINITY;
  int rows_after_start = 0;
  int rows_tracked = 0;  // every estimate within 10 % of the true λ2
  double most_above = 0.0;  // the largest λ̂2 − λ2: the unsafe side, a graph thinner than it reads
  double most_below = 0.0;
  for (const auto& row : log.connectivity) {
    min_lambda2 = std::fmin(min_lambda2, row.truth.lambda2);
    if (row.t_s < 20.0) continue;  // the estimators' cold start
    ++rows_after_start;
    bool tracked = true;
    for (const double estimate : row.lambda2_estimates) {
      tracked = tracked && std::fabs(estimate - row.truth.lambda2) <= 0.1 * row.truth.lambda2;
      // Near k1/k2, where its faithful range ends, the estimate bends below the truth
      // (docs/framework.md §12.2): measured 0.25 below at λ2 = 3.9.
      if (row.truth.lambda2 < 0.875 * kFaithfulBelow) most_below = std::fmin(most_below, estimate - row.truth.lambda2);
      most_above = std::fmax(most_above, estimate - row.truth.lambda2);
    }
    rows_tracked += tracked ? 1 : 0;
  }
  const double tracked_share = static_cast<double>(rows_tracked) / rows_after_start;
  double min_pair_m = INFINITY;
  for (const auto& row : log.metrics) min_pair_m = std::fmin(min_pair_m, row.truth.min_pair_distance_m);
  const double done_s = time_to_reach(log, 0.01);
  print_message("connected: min true lambda2 %.3f, every estimate within 10%% of it at %.1f%% of the "
                "logged steps after 20 s, estimates from %.3f below (away from k1/k2) to %.3f above it, xi/xi0 <= 0.01 at %.1f s, "
                "closest pair %.3f m\n",
                min_lambda2, 100.0 * tracked_share, -most_below, most_above, done_s, min_pair_m);
  // Measured 1.27. With the estimator's gains and rounds before 2026-12-25 it was 0.94, and over
  // DDS one run in five split the graph.
  assert_true(min_lambda2 > 1.0);
  assert_true(done_s < 500.0);  // measured 418 s
  assert_true(log.metrics.back().xi_norm <= 0.01);
  assert_true(min_pair_m > 0.5);
  for (const std::int64_t errors : log.controller_errors) assert_int_equal(errors, 0);
  // The estimates follow the truth except for a few seconds when the graph thins fast: then
  // they trail it, above it, by up to 0.44 (at λ2 ≈ 1.5; 1.0–1.35 with half the gains). With 4
  // rounds a period they swung from 4.5 below to 4.8 above it when the team gathered.
  assert_true(tracked_share > 0.98);  // measured 99.5 %
  assert_true(most_above < 0.7);
  assert_true(most_below > -0.2);     // measured −0.04
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(without_control_the_graph_breaks),
      cmocka_unit_test(with_control_the_graph_holds_and_the_task_completes),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
