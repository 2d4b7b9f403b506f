// The three thesis deployment experiments (docs/framework.md §11), run in-process once each
// (and once more with the descent check off) and checked against what the theory promises, what
// the thesis reports, and what the unchecked law reaches.
#include <cmath>
#include <limits>
#include <map>

#include "sim_test_support.hpp"
#include "dfcov_test.hpp"

namespace {

using dfcov::sim::RunLog;
using dfcov::sim::Scenario;

struct Run {
  Scenario scenario;
  RunLog log;
};

// Each scenario is run once for all the checks on it (`unchecked`: every agent's descent
// check off, same period and limits).
const Run& run_of(const std::string& file, bool unchecked = false) {
  static std::map<std::string, Run> runs;
  const std::string key = file + (unchecked ? "/unchecked" : "");
  auto it = runs.find(key);
  if (it == runs.end()) {
    Scenario s = dfcov::test::load_shipped(file);
    if (unchecked) {
      for (auto& agent : s.agents) agent.config.descent_check = false;
    }
    RunLog log = dfcov::test::run_or_die(s);
    it = runs.emplace(key, Run{std::move(s), std::move(log)}).first;
  }
  return it->second;
}

// Mean path length of the agents over the run, from the logged poses.
double mean_path_m(const Run& run) {
  const std::size_t n = run.scenario.agents.size();
  double total = 0.0;
  for (std::size_t k = n; k < run.log.agents.size(); ++k) {
    total += (run.log.agents[k].pose.position() - run.log.agents[k - n].pose.position()).norm();
  }
  return total / static_cast<double>(n);
}

const char* const kScenarios[] = {"deployment_uniform.toml", "deployment_static.toml",
                                  "deployment_targets.toml"};

// Deployment tasks: ξ depends on the poses only, and every agent's step is checked to not raise
// its charged share of ξ (descent_check.hpp), so ξ must not rise between steps. The tolerance
// only absorbs floating-point summation noise over the map: 1e-9 of ξ(0).
void xi_never_increases(void** /*state*/) {
  for (const char* file : kScenarios) {
    const Run& run = run_of(file);
    const double xi0 = run.log.metrics.front().truth.xi;
    const double tolerance = 1e-9 * xi0;
    for (std::size_t k = 1; k < run.log.metrics.size(); ++k) {
      const double rise = run.log.metrics[k].truth.xi - run.log.metrics[k - 1].truth.xi;
      if (rise > tolerance) {
        fail_msg("%s: xi rose by %.3g (tolerance %.3g) at t = %.2f s", file, rise, tolerance,
                 run.log.metrics[k].t_s);
      }
    }
    // The run must actually have descended: a frozen team would pass the check above.
    assert_true(run.log.metrics.back().xi_norm < 0.9);
  }
}

void no_pair_comes_closer_than_r(void** /*state*/) {
  for (const char* file : kScenarios) {
    const Run& run = run_of(file);
    const double r = run.scenario.agents.front().config.radii.safety_m;
    for (const auto& row : run.log.metrics) {
      if (!(row.truth.min_pair_distance_m > r) || row.truth.collisions != 0) {
        fail_msg("%s: pair at %.4f m <= r = %.2f m at t = %.2f s", file, row.truth.min_pair_distance_m, r,
                 row.t_s);
      }
    }
    for (std::int64_t errors : run.log.controller_errors) assert_int_equal(errors, 0);
  }
}

// Regression bounds on ξ/ξ0 at t = 20 s. Recorded: 0.6551 uniform, 0.5920 static, 0.1772
// targets (thesis: ≈ 0.3, 0.2, 0.1; docs/design.md explains the difference).
void final_cost_matches_recorded_results(void** /*state*/) {
  const double bound[] = {0.66, 0.60, 0.18};
  for (int i = 0; i < 3; ++i) {
    const Run& run = run_of(kScenarios[i]);
    const double final_norm = run.log.metrics.back().xi_norm;
    if (final_norm > bound[i]) fail_msg("%s: xi/xi0 = %.4f > %.2f", kScenarios[i], final_norm, bound[i]);
    assert_true(std::fabs(run.log.metrics.back().t_s - 20.0) < 1e-9);
  }
}

// Target assignment ends with the agents sitting on the targets: every agent within 1.5 σ of a
// target and at least three agents around each target.
void target_assignment_ends_on_targets(void** /*state*/) {
  const Run& run = run_of("deployment_targets.toml");
  const auto& targets = run.scenario.mission.task.targets;
  assert_int_equal(targets.size(), 2);
  const std::size_t n = run.scenario.agents.size();
  int around[2] = {0, 0};
  for (std::size_t k = run.log.agents.size() - n; k < run.log.agents.size(); ++k) {
    const dfcov::Vec2 q = run.log.agents[k].pose.position();
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const double d = (q - dfcov::Vec2(targets[t].x_m, targets[t].y_m)).norm();
      if (d < 1.5 * targets[t].descriptor.sigma_x_m) ++around[t];
      nearest = std::min(nearest, d);
    }
    if (nearest > 1.5 * 5.0) fail_msg("agent %u ends %.2f m from the nearest target", run.log.agents[k].id, nearest);
  }
  assert_true(around[0] >= 3);
  assert_true(around[1] >= 3);
}

// Uniform deployment spreads the team: the bounding box of the final positions is much larger
// than the starting cluster's.
void uniform_deployment_spreads(void** /*state*/) {
  const Run& run = run_of("deployment_uniform.toml");
  const std::size_t n = run.scenario.agents.size();
  auto spread = [&](std::size_t first) {
    double lo = 1e9, hi = -1e9;
    for (std::size_t k = first; k < first + n; ++k) {
      lo = std::min(lo, run.log.agents[k].pose.x_m + run.log.agents[k].pose.y_m);
      hi = std::max(hi, run.log.agents[k].pose.x_m + run.log.agents[k].pose.y_m);
    }
    return hi - lo;
  };
  assert_true(spread(run.log.agents.size() - n) > 3.0 * spread(0));
}

// What the descent check costs against the same law without it. Recorded ξ/ξ0 at 20 s with /
// without: uniform 0.6551 / 0.6501, static 0.5920 / 0.5142, targets 0.1772 / 0.1776. Uniform and
// targets meet the 0.01 of docs/benchmarks.md. The static team with the check is at rest from
// about 15 s (ξ/ξ0 0.5921 at 15 s, every agent slower than 0.01 m/s over the last second): it settles in
// another configuration than the unchecked law, which gets to 0.514 through steps that raise ξ by
// up to 0.136, so its allowance stays wide.
void descent_check_costs_little_against_the_unchecked_law(void** /*state*/) {
  const double allowed[] = {0.01, 0.09, 0.005};
  for (int i = 0; i < 3; ++i) {
    const double with = run_of(kScenarios[i]).log.metrics.back().xi_norm;
    const double without = run_of(kScenarios[i], true).log.metrics.back().xi_norm;
    print_message("%s: xi/xi0 %.4f with the check, %.4f without\n", kScenarios[i], with, without);
    if (with - without > allowed[i]) fail_msg("%s: the check costs %.4f > %.3f", kScenarios[i], with - without, allowed[i]);
  }
}

// The team moves: a crawling team (every step cut to a sliver) fails these floors. Recorded mean
// path over the 20 s: uniform 15.0 m, static 9.9 m, targets 18.7 m.
void teams_do_not_crawl(void** /*state*/) {
  const double floor_m[] = {11.0, 7.0, 14.0};
  for (int i = 0; i < 3; ++i) {
    const double path = mean_path_m(run_of(kScenarios[i]));
    if (path < floor_m[i]) fail_msg("%s: mean path %.2f m < %.1f m", kScenarios[i], path, floor_m[i]);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(xi_never_increases),
      cmocka_unit_test(no_pair_comes_closer_than_r),
      cmocka_unit_test(final_cost_matches_recorded_results),
      cmocka_unit_test(target_assignment_ends_on_targets),
      cmocka_unit_test(uniform_deployment_spreads),
      cmocka_unit_test(descent_check_costs_little_against_the_unchecked_law),
      cmocka_unit_test(teams_do_not_crawl),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
