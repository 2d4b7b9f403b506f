// The thesis' effective-coverage experiment among obstacles the agents sense themselves
// (thesis Ch. 3, docs/obstacles.md): three static obstacles, then three static and two moving
// ones. At every step no agent comes closer than r_o to an obstacle surface and no pair closer
// than r; at the end at least 99 % of the reachable cells are covered.
#include <cmath>

#include "sim_test_support.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

void check_run(const char* file, double expected_closest_m) {
  const dfcov::sim::Scenario scenario = dfcov::test::load_shipped(file);
  const dfcov::sim::RunLog log = dfcov::test::run_or_die(scenario);
  double closest_pair_m = INFINITY;
  for (const auto& row : log.metrics) {
    assert_int_equal(row.truth.collisions, 0);
    closest_pair_m = std::fmin(closest_pair_m, row.truth.min_pair_distance_m);
  }
  const auto& last = log.metrics.back().truth;
  print_message("%s: closest approach to an obstacle %.3f m (r_o %.2f, R_o %.2f), closest pair %.3f m, "
                "reachable cells covered %.4f, xi/xi0 %.2e\n",
                file, log.min_obstacle_distance_m, scenario.obstacle_radii.safety_m,
                scenario.obstacle_radii.detection_m, closest_pair_m, last.covered_fraction_reachable,
                log.metrics.back().xi_norm);
  assert_true(log.min_obstacle_distance_m > scenario.obstacle_radii.safety_m);
  assert_int_equal(log.obstacle_collision_agent_steps, 0);
  // The agents did meet the obstacles: the barrier acted (measured 1.10–1.14 m, inside R_o).
  assert_true(log.min_obstacle_distance_m < scenario.obstacle_radii.detection_m);
  assert_true(std::fabs(log.min_obstacle_distance_m - expected_closest_m) < 0.3);
  assert_true(closest_pair_m > 0.5);
  assert_true(last.covered_fraction_reachable >= 0.99);
  for (const std::int64_t errors : log.controller_errors) assert_int_equal(errors, 0);
}

void static_obstacles(void** /*state*/) { check_run("effective_coverage_obstacles.toml", 1.10); }
void moving_obstacles(void** /*state*/) { check_run("effective_coverage_moving_obstacles.toml", 1.14); }

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(static_obstacles),
      cmocka_unit_test(moving_obstacles),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
