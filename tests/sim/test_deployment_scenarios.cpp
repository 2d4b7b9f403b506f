// The three thesis deployment experiments (docs/framework.md §11), run in-process once each
// (and once more with the descent check off) and checked against what the theory promises, what
// the thesis reports, and what the unchecked law reaches.
#include <algorithm>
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

// Regression bounds on ξ/ξ0 at t = 20 s. Recorded: 0.6505 uniform, 0.5139 static, 0.1771
// targets (thesis: ≈ 0.3, 0.2, 0.1; docs/design.md explains the difference).
void final_cost_matches_recorded_results(void** /*state*/) {
  const double bound[] = {0.66, 0.52, 0.18};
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

// What the descent check costs against the same law without it: at most 0.01 of ξ/ξ0 (the
// target of docs/benchmarks.md). Recorded ξ/ξ0 at 20 s with / without: uniform 0.6505 / 0.6501,
// static 0.5139 / 0.5142, targets 0.1771 / 0.1776. With the coarse charge alone the static team
// ended at 0.5920: the check held two field-of-view agents' turns back while the team was
// bunched, and the team came to rest elsewhere; the refined charge lets those turns through.
void descent_check_costs_little_against_the_unchecked_law(void** /*state*/) {
  const double allowed[] = {0.01, 0.01, 0.01};
  for (int i = 0; i < 3; ++i) {
    const double with = run_of(kScenarios[i]).log.metrics.back().xi_norm;
    const double without = run_of(kScenarios[i], true).log.metrics.back().xi_norm;
    print_message("%s: xi/xi0 %.4f with the check, %.4f without\n", kScenarios[i], with, without);
    if (with - without > allowed[i]) fail_msg("%s: the check costs %.4f > %.3f", kScenarios[i], with - without, allowed[i]);
  }
}

// The static team with the check comes to rest where the unchecked law rests too: from its
// final poses the law without the check moves no agent by more than 5 cm in 5 s and changes ξ
// by less than 0.1 %. So the check did not stall the team short of an equilibrium (it would
// then move off at once). It fails if the check freezes the team from 6 s on. Recorded: at most
// 1.2 cm, ξ +0.06 %.
void checked_static_team_rests_where_the_unchecked_law_rests(void** /*state*/) {
  const Run& run = run_of("deployment_static.toml");
  Scenario s = run.scenario;
  const std::size_t n = s.agents.size();
  for (std::size_t k = run.log.agents.size() - n; k < run.log.agents.size(); ++k) {
    for (auto& agent : s.agents) {
      if (agent.config.id == run.log.agents[k].id) agent.start = run.log.agents[k].pose;
    }
  }
  for (auto& agent : s.agents) agent.config.descent_check = false;
  s.duration_s = 5.0;
  s.task_map_times_s.clear();
  const RunLog log = dfcov::test::run_or_die(s);
  const double xi_start = log.metrics.front().truth.xi;
  assert_true(std::fabs(xi_start / run.log.metrics.back().truth.xi - 1.0) < 1e-9);
  const double xi_change = log.metrics.back().truth.xi / xi_start - 1.0;
  if (!(std::fabs(xi_change) < 1e-3)) fail_msg("the unchecked law changes xi by %.3g from the checked rest", xi_change);
  double most_m = 0.0;
  for (std::size_t k = log.agents.size() - n; k < log.agents.size(); ++k) {
    const std::uint16_t id = log.agents[k].id;
    for (const auto& agent : s.agents) {
      if (agent.config.id != id) continue;
      const double moved_m = (log.agents[k].pose.position() - agent.start.position()).norm();
      if (!(moved_m < 0.05)) fail_msg("agent %u moves %.3f m from the checked rest", id, moved_m);
      most_m = std::max(most_m, moved_m);
    }
  }
  print_message("from the checked rest, the unchecked law: xi %+.2e, at most %.4f m\n", xi_change, most_m);
}

// The team moves: a crawling team (every step cut to a sliver) fails these floors. Recorded mean
// path over the 20 s: uniform 15.5 m, static 11.4 m, targets 18.7 m.
void teams_do_not_crawl(void** /*state*/) {
  const double floor_m[] = {11.0, 9.0, 14.0};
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
      cmocka_unit_test(checked_static_team_rests_where_the_unchecked_law_rests),
      cmocka_unit_test(teams_do_not_crawl),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
