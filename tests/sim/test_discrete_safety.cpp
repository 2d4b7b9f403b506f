// Discrete time is not continuous time: the barrier l is zero once ρ ≤ r, so a single step
// across r would remove all protection. These runs start crowded and fast, from slightly
// perturbed starts, and check that no pair ever comes within r (step_guard.hpp).
#include <cmath>
#include <limits>

#include "sim_test_support.hpp"
#include "dfcov_test.hpp"

namespace {

using dfcov::sim::Scenario;

double min_pair_distance(const dfcov::sim::RunLog& log) {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& row : log.metrics) m = std::min(m, row.truth.min_pair_distance_m);
  return m;
}

// Every agent as fast as the guard rule allows (v·T ≤ share·(R − r)).
void make_fast(Scenario& s, double collision_gain) {
  for (auto& a : s.agents) {
    a.config.limits.max_speed_mps = 0.999 * dfcov::ctrl::max_safe_speed_mps(a.config);
    a.config.limits.max_turn_radps = 4.0;
    a.config.gains.collision = collision_gain;
  }
}

// The eight thesis agents packed 0.55–0.75 m apart around the first target, where they all
// want to be, with random offsets and headings; collision avoidance on and off (the guard alone).
void crowded_perturbed_starts_never_cross_r(void** /*state*/) {
  dfcov::test::Rng rng(20261213);
  for (int trial = 0; trial < 6; ++trial) {
    Scenario s = dfcov::test::load_shipped("deployment_targets.toml");
    s.duration_s = 4.0;
    s.task_map_times_s.clear();
    make_fast(s, trial % 2 == 0 ? 1.0 : 0.0);
    const double spacing_m = 0.6 + 0.05 * trial;
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      const double jitter = 0.02;
      s.agents[i].start.x_m = 10.0 + spacing_m * static_cast<double>(i % 3) + rng.uniform(-jitter, jitter);
      s.agents[i].start.y_m = 10.0 + spacing_m * static_cast<double>(i / 3) + rng.uniform(-jitter, jitter);
      s.agents[i].start.theta_rad = rng.angle();
    }
    const double r = s.agents.front().config.radii.safety_m;
    const dfcov::sim::RunLog log = dfcov::test::run_or_die(s);
    const double closest = min_pair_distance(log);
    if (!(closest > r)) fail_msg("trial %d: pair at %.4f m <= r = %.2f m", trial, closest, r);
    for (const auto& row : log.metrics) assert_int_equal(row.truth.collisions, 0);
  }
}

// Two agents on either side of one target, heading for it at full speed with the barrier
// switched off: only the guard stands between them. They must stop short of r, and not far
// short: the guard lets them close most of the gap.
void head_on_at_full_speed_stops_short_of_r(void** /*state*/) {
  for (int dynamics = 0; dynamics < 2; ++dynamics) {
    Scenario s = dfcov::test::load_shipped("deployment_targets.toml");
    s.duration_s = 3.0;
    s.task_map_times_s.clear();
    s.agents.resize(2);
    s.mission.task.targets.pop_back();  // one narrow, demanding target at (10, 10): both want its centre
    s.mission.task.targets[0].descriptor.amplitude = 20.0;
    s.mission.task.targets[0].descriptor.sigma_x_m = 1.0;
    s.mission.task.targets[0].descriptor.sigma_y_m = 1.0;
    make_fast(s, 0.0);
    for (int i = 0; i < 2; ++i) {
      auto& a = s.agents[static_cast<std::size_t>(i)];
      a.config.dynamics = dynamics == 0 ? dfcov::ctrl::DynamicsKind::single_integrator
                                        : dfcov::ctrl::DynamicsKind::unicycle;
      a.config.adf = s.agents.front().config.adf;
      a.config.adf.kind = dfcov::ctrl::AdfKind::gaussian;
      a.config.adf.sigma_y_m = a.config.adf.sigma_x_m;
      a.start = dfcov::Pose{i == 0 ? 7.0 : 13.0, 10.0 + 1e-3 * i, i == 0 ? 0.0 : dfcov::kPi};
    }
    const double r = s.agents.front().config.radii.safety_m;
    const dfcov::sim::RunLog log = dfcov::test::run_or_die(s);
    const double closest = min_pair_distance(log);
    if (!(closest > r)) fail_msg("dynamics %d: pair at %.5f m <= r", dynamics, closest);
    if (!(closest < r + 0.2)) fail_msg("dynamics %d: the guard held them %.3f m apart", dynamics, closest);
  }
}

// Waypoint guidance −α(p − w) is fast far from the waypoint and modes switch every few
// seconds: the guard must hold under both. The five agents of the effective-coverage experiment
// start packed 0.55–0.8 m apart in the middle of a 40 m square, at full speed, with perturbed
// starts.
void effective_coverage_from_crowded_starts_never_crosses_r(void** /*state*/) {
  dfcov::test::Rng rng(42);
  for (int trial = 0; trial < 4; ++trial) {
    Scenario s = dfcov::test::load_shipped("effective_coverage.toml");
    s.grid.cols = s.grid.rows = 40;  // a 40 m square, so the team soon needs waypoints
    s.duration_s = 60.0;
    s.task_map_times_s.clear();
    make_fast(s, trial % 2 == 0 ? 1.0 : 0.0);
    const double spacing_m = 0.55 + 0.08 * trial;
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      s.agents[i].start.x_m = 20.0 + spacing_m * static_cast<double>(i % 3) + rng.uniform(-0.02, 0.02);
      s.agents[i].start.y_m = 20.0 + spacing_m * static_cast<double>(i / 3) + rng.uniform(-0.02, 0.02);
      s.agents[i].start.theta_rad = rng.angle();
    }
    const double r = s.agents.front().config.radii.safety_m;
    const dfcov::sim::RunLog log = dfcov::test::run_or_die(s);
    const double closest = min_pair_distance(log);
    if (!(closest > r)) fail_msg("trial %d: pair at %.4f m <= r = %.2f m", trial, closest, r);
    bool waypoints_used = false;
    for (const auto& row : log.agents) waypoints_used = waypoints_used || row.mode == "waypoint";
    assert_true(waypoints_used);  // the run exercised the waypoint law and its switches
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(crowded_perturbed_starts_never_cross_r),
      cmocka_unit_test(head_on_at_full_speed_stops_short_of_r),
      cmocka_unit_test(effective_coverage_from_crowded_starts_never_crosses_r),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
