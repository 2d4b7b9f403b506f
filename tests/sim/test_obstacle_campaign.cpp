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

namespace {

using dfcov::Vec2;
using dfcov::test::Rng;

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

// Replaces the [[obstacles]] entries and the agents' starts of the base scenario.
std::string random_layout(const std::string& base, Rng& rng, double duration_s) {
  std::string s = base;
  const std::size_t first = s.find("[[obstacles]]");
  const std::size_t output = s.find("[output]");
  std::ostringstream obstacles;
  obstacles.precision(10);
  obstacles << "[obstacles_defaults]\nspeed_bound_mps = 0.5\n\n";
  for (int k = 0; k < 4; ++k) {
    const double x = rng.uniform(15.0, 85.0);
    const double y = rng.uniform(15.0, 85.0);
    if (rng.chance(0.5)) {
      obstacles << "[[obstacles]]\nkind = \"circle\"\ncenter_m = [" << x << ", " << y << "]\nradius_m = "
                << rng.uniform(1.0, 6.0) << "\n\n";
    } else {
      obstacles << "[[obstacles]]\nkind = \"rectangle\"\nmin_m = [" << x << ", " << y << "]\nmax_m = ["
                << x + rng.uniform(1.0, 12.0) << ", " << y + rng.uniform(1.0, 6.0) << "]\nangle_deg = "
                << rng.uniform(0.0, 90.0) << "\n\n";
    }
  }
  for (int k = 0; k < 2; ++k) {
    const double heading = rng.angle();
    const double speed = rng.uniform(0.1, 0.5);
    obstacles << "[[obstacles]]\nkind = \"circle\"\ncenter_m = [" << rng.uniform(20.0, 80.0) << ", "
              << rng.uniform(20.0, 80.0) << "]\nradius_m = " << rng.uniform(1.0, 3.0) << "\nvelocity_mps = ["
              << speed * std::cos(heading) << ", " << speed * std::sin(heading) << "]\n\n";
  }
  s = s.substr(0, first) + obstacles.str() + s.substr(output);
  // Random starts at least 3 m apart (the loader refuses those too near an obstacle): replace
  // each `start = [...]` in turn.
  std::vector<Vec2> starts;
  std::size_t at = 0;
  while ((at = s.find("start = [", at)) != std::string::npos) {
    const std::size_t end = s.find(']', at);
    Vec2 q;
    bool apart = false;
    while (!apart) {
      q = Vec2(rng.uniform(3.0, 97.0), rng.uniform(3.0, 97.0));
      apart = true;
      for (const Vec2& other : starts) apart = apart && (q - other).norm() >= 3.0;
    }
    starts.push_back(q);
    std::ostringstream start;
    start.precision(10);
    start << "start = [" << q.x() << ", " << q.y() << ", " << rng.angle() << "]";
    s.replace(at, end + 1 - at, start.str());
    at += start.str().size();
  }
  // No map pictures: they would have to fall within the shorter run.
  const std::size_t maps = s.find("task_map_times_s = ");
  s.replace(maps, s.find('\n', maps) - maps, "task_map_times_s = []");
  const std::size_t duration = s.find("duration_s = ");
  s.replace(duration, s.find('\n', duration) - duration, "duration_s = " + std::to_string(duration_s));
  return s;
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
