// A randomised campaign of obstacle layouts and starts (thesis Ch. 3, docs/obstacles.md): the
// effective-coverage team among four static obstacles and two moving ones (speed bound
// 0.5 m/s), each run from random starts. In every run, at every step: no agent closer than
// r_o to an obstacle surface, no pair closer than r, no controller error. The layouts go
// through the scenario loader, so a start inside or too near an obstacle is refused there and
// redrawn.
//
// CI runs DFCOV_OBSTACLE_CAMPAIGN_RUNS runs (12) of 60 s; the recorded campaign in
// docs/obstacles.md ran 200 of 120 s with the same program and a larger count.
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "scenario/file_text.hpp"
#include "sim_test_support.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers
#include "obstacle_layouts.hpp"

namespace {

using dfcov::test::Rng;
using dfcov::test::random_layout;

int campaign_runs() {
  const char* text = std::getenv("DFCOV_OBSTACLE_CAMPAIGN_RUNS");
  return text != nullptr ? std::atoi(text) : 12;
}
double campaign_duration_s() {
  const char* text = std::getenv("DFCOV_OBSTACLE_CAMPAIGN_DURATION_S");
  return text != nullptr ? std::atof(text) : 60.0;
}

std::string read_base() {
  const std::string path = std::string(DFCOV_SCENARIO_DIR) + "/effective_coverage_obstacles.toml";
  std::string reason;
  const std::optional<std::string> text = dfcov::sim::scenario_read::read_file_text(path, reason);
  if (!text) {
    std::fprintf(stderr, "%s\n", reason.c_str());
    std::abort();
  }
  return *text;
}

void no_run_ever_touches_an_obstacle_or_a_neighbour(void** /*state*/) {
  const std::string base = read_base();
  Rng rng(2026);
  const int runs = campaign_runs();
  int done = 0;
  int redrawn = 0;
  int barrier_engaged = 0;  // runs in which some agent came inside R_o
  double closest_m = INFINITY;
  double closest_pair_m = INFINITY;
  while (done < runs) {
    const std::string text = random_layout(base, rng, campaign_duration_s());
    dfcov::sim::ScenarioLoad load = dfcov::sim::load_scenario_text(text, "campaign");
    if (!load.scenario) {
      if (redrawn == 0) std::fprintf(stderr, "first refusal: %s\n", load.errors.front().to_string().c_str());
      ++redrawn;  // a start inside or too near an obstacle, or agents too close: the loader said no
      assert_true(redrawn < 50 * runs);
      continue;
    }
    const dfcov::sim::Scenario& scenario = *load.scenario;
    const dfcov::sim::RunLog log = dfcov::test::run_or_die(scenario);
    const double r_o = scenario.obstacle_radii.safety_m;
    for (const auto& row : log.metrics) {
      assert_int_equal(row.truth.collisions, 0);
      closest_pair_m = std::fmin(closest_pair_m, row.truth.min_pair_distance_m);
    }
    if (!(log.min_obstacle_distance_m > r_o) || log.obstacle_collision_agent_steps != 0) {
      std::fprintf(stderr, "run %d: closest %.3f m (r_o %.2f), %lld agent-steps inside; layout:\n%s\n", done,
                   log.min_obstacle_distance_m, r_o, static_cast<long long>(log.obstacle_collision_agent_steps),
                   text.c_str());
    }
    assert_true(log.min_obstacle_distance_m > r_o);
    assert_int_equal(log.obstacle_collision_agent_steps, 0);
    for (const std::int64_t errors : log.controller_errors) assert_int_equal(errors, 0);
    if (log.min_obstacle_distance_m < scenario.obstacle_radii.detection_m) ++barrier_engaged;
    closest_m = std::fmin(closest_m, log.min_obstacle_distance_m);
    ++done;
  }
  print_message("%d runs of %.0f s (%d layouts redrawn): closest approach to an obstacle %.3f m, closest pair "
                "%.3f m, barrier engaged in %d runs\n",
                runs, campaign_duration_s(), redrawn, closest_m, closest_pair_m, barrier_engaged);
  assert_true(closest_pair_m > 0.5);
  assert_true(barrier_engaged * 2 >= runs);  // the campaign really tests the barrier and the guard
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(no_run_ever_touches_an_obstacle_or_a_neighbour),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
