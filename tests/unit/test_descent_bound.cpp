// The team descent bound of the discrete-time check (descent_check.hpp, docs/framework.md §9.2).
//
// Coverage. For a team of N agents at one instant, each knowing every other as a covering
// neighbour (its ADF, reach v_max·T and turn ω_max·T), each agent i evaluates
// potential_change for its own next pose p_i' (|q_i' − q_i| ≤ v_i,max·T, |θ_i' − θ_i| ≤
// ω_i,max·T). Whatever the others do within their limits, the true change of the team's ξ,
// computed from scratch with accumulate_adf over the whole team and total_cost, must satisfy
//   ξ(p') − ξ(p) ≤ Σ_i (own_i + interaction_i)/β.
// Random teams of 2–6 agents (Gaussian, rotated anisotropic Gaussian, field of view,
// polynomial), clustered or spread over a 30 m map of 0.5 m or 1 m cells, uniform and static
// sinusoid tasks, absolute error with p = 2 and p = 3 and relative error with p = 2 (and a case
// with random σ weights), with every agent moving at random within its limits or at the extremes
// (full speed and full turn, all towards the team's centre, all in one direction).
//
// Negative control: without the interaction charge (own terms only) the bound must fail in some
// trials (it fails in about half of them), so the test would notice if the charge were dropped;
// and N identical agents making the same move on an everywhere-under-covered task with f'' ≡ L
// meet the bound with equality, so it would notice a charge made smaller than the proof's.
// Observed over the default 1,120 random trials: max (Δξ − Σown)/Σinteraction ≈ 0.50 (0.80 in
// a search of 33,600 trials with DFCOV_DESCENT_TRIALS_SCALE=30).
//
// Barrier. With r = 0.5, R = 1, the change of v = Σ_i Σ_{j≠i} l(ρ_ij) over the team is at most
// Σ_i barrier_i/γ for moves whose approach towards every other agent is at most 0.45·(ρ − r_g),
// r_g = r + 0.02(R − r) (the step guard's rule).
//
// Tolerances. Both are inequalities that hold exactly in real arithmetic. The two sides are sums
// over ≤ 3600 cells of values computed with different roundings (the team map sums the agents
// in another order than the work areas), so we allow 1e-9·|ξ| (resp. 1e-9·(v + v') + 1e-12) of
// rounding; observed excesses of Δξ over the charge are ≤ 6e-15·|ξ| (teams with no overlap,
// where the bound is an equality).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/decide/collision_term.hpp"
#include "dfcov/controller/decide/coverage_term.hpp"
#include "dfcov/controller/decide/descent_check.hpp"
#include "dfcov/controller/decide/work_area.hpp"
#include "dfcov/controller/task/cost.hpp"
#include "dfcov/controller/task/task_field.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers
#include "random_adf.hpp"

namespace {

using dfcov::Box;
using dfcov::GridSpec;
using dfcov::kPi;
using dfcov::Pose;
using dfcov::Span;
using dfcov::Status;
using dfcov::Vec2;
using dfcov::ctrl::AdfKind;
using dfcov::ctrl::AdfParams;
using dfcov::ctrl::CollisionRadii;
using dfcov::ctrl::CostParams;
using dfcov::ctrl::CoveringNeighbour;
using dfcov::ctrl::DescentParams;
using dfcov::ctrl::ErrorKind;
using dfcov::ctrl::kMaxMapCells;
using dfcov::ctrl::PlacedAdf;
using dfcov::ctrl::PotentialChange;
using dfcov::ctrl::TaskField;
using dfcov::ctrl::TaskKind;
using dfcov::ctrl::TaskSpec;
using dfcov::ctrl::WorkArea;
using dfcov::test::Rng;
using dfcov::test::random_adf;

constexpr std::size_t kMaxTeam = 6;

// For longer searches by hand: -DDFCOV_DESCENT_TRIALS_SCALE=100 -DDFCOV_DESCENT_SEED=7.
#ifndef DFCOV_DESCENT_TRIALS_SCALE
#define DFCOV_DESCENT_TRIALS_SCALE 1
#endif
#ifndef DFCOV_DESCENT_SEED
#define DFCOV_DESCENT_SEED 0
#endif
constexpr int kScale = DFCOV_DESCENT_TRIALS_SCALE;
constexpr std::uint64_t kSeedOffset = DFCOV_DESCENT_SEED;

// Large state in static storage: the work area of a tick and full-map rasters.
WorkArea g_work;
TaskField g_task;
std::array<double, kMaxMapCells> g_coverage;
std::array<float, kMaxMapCells> g_weights;

struct Agent {
  PlacedAdf adf;
  double reach_m = 0.0;  // v_max·T
  double turn_rad = 0.0;  // ω_max·T
};

void set_task(const GridSpec& grid, TaskKind kind, double level) {
  assert_status(g_task.configure(grid), Status::ok);
  TaskSpec spec;
  spec.kind = kind;
  spec.uniform_level = level;  // static_density: the default sinusoid, d* ∈ [0, 2]
  assert_status(g_task.set_task(spec), Status::ok);
  assert_true(g_task.ready());
}

// N agents: clustered within ±cluster of a random centre, or anywhere on the map.
std::size_t draw_team(Rng& rng, const GridSpec& grid, Agent* team) {
  const std::size_t n = static_cast<std::size_t>(rng.integer(2, static_cast<int>(kMaxTeam)));
  const Box b = grid.bounds();
  const bool clustered = rng.chance(0.7);
  const double cluster = rng.uniform(1.0, 5.0);
  const Vec2 centre(rng.uniform(b.min_x_m + 2.0, b.max_x_m - 2.0), rng.uniform(b.min_y_m + 2.0, b.max_y_m - 2.0));
  for (std::size_t i = 0; i < n; ++i) {
    Agent& a = team[i];
    a.adf.params = random_adf(rng);
    if (clustered) {
      a.adf.pose = Pose{centre.x() + rng.uniform(-cluster, cluster), centre.y() + rng.uniform(-cluster, cluster),
                        rng.angle()};
    } else {
      a.adf.pose = Pose{rng.uniform(b.min_x_m, b.max_x_m), rng.uniform(b.min_y_m, b.max_y_m), rng.angle()};
    }
    a.reach_m = std::pow(10.0, rng.uniform(-1.3, std::log10(1.5)));  // 5 cm … 1.5 m per period
    a.turn_rad = rng.chance(0.2) ? 0.0 : rng.uniform(0.05, 1.2);
    assert_true(WorkArea::fits(grid, a.adf.params, a.reach_m));
  }
  return n;
}

enum class MoveMode { random, full, to_centre, same_direction };

// Legal next poses for the whole team.
void draw_moves(Rng& rng, const Agent* team, std::size_t n, MoveMode mode, Pose* next) {
  Vec2 centre = Vec2::Zero();
  for (std::size_t i = 0; i < n; ++i) centre += team[i].adf.pose.position();
  centre /= static_cast<double>(n);
  const double common_dir = rng.angle();
  const double common_turn_sign = rng.chance(0.5) ? 1.0 : -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Agent& a = team[i];
    const Pose& p = a.adf.pose;
    double dir = rng.angle();
    double dist = a.reach_m * std::sqrt(rng.unit());
    double turn = rng.uniform(-a.turn_rad, a.turn_rad);
    switch (mode) {
      case MoveMode::random:
        if (rng.chance(0.3)) dist = a.reach_m;
        if (rng.chance(0.3)) turn = rng.chance(0.5) ? a.turn_rad : -a.turn_rad;
        break;
      case MoveMode::full:
        dist = a.reach_m;
        turn = rng.chance(0.5) ? a.turn_rad : -a.turn_rad;
        break;
      case MoveMode::to_centre: {
        const Vec2 to = centre - p.position();
        dir = to.norm() > 0.0 ? std::atan2(to.y(), to.x()) : dir;
        dist = a.reach_m;
        turn = common_turn_sign * a.turn_rad;
        break;
      }
      case MoveMode::same_direction:
        dir = common_dir;
        dist = a.reach_m;
        turn = common_turn_sign * a.turn_rad;
        break;
    }
    // Stay within the limits despite rounding: (1 − 1e-12) of the reach at most.
    dist *= 1.0 - 1e-12;
    turn *= 1.0 - 1e-12;
    next[i] = Pose{p.x_m + dist * std::cos(dir), p.y_m + dist * std::sin(dir), p.theta_rad + turn};
  }
}

// ξ of the team from scratch: accumulate every ADF over the whole map, then total_cost.
double team_xi(const GridSpec& grid, const CostParams& cost, Span<const float> weights, const Agent* team,
               const Pose* poses, std::size_t n) {
  const std::size_t cells = grid.cell_count();
  std::fill(g_coverage.begin(), g_coverage.begin() + static_cast<std::ptrdiff_t>(cells), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    dfcov::ctrl::accumulate_adf(grid, PlacedAdf{team[i].adf.params, poses[i]}, Span<double>(g_coverage.data(), cells));
  }
  return dfcov::ctrl::total_cost(g_task, cost, Span<const double>(g_coverage.data(), cells), weights);
}

// What agent i charges for its move to `next`, seeing every other agent as a covering neighbour;
// `refined`, when given, gets its refined charge for the cross terms (refined_interaction).
PotentialChange agent_charge(const CostParams& cost, Span<const float> weights, const Agent* team, std::size_t n,
                             std::size_t i, const Pose& next, Span<const Vec2> bodies, const DescentParams& params,
                             double* refined = nullptr) {
  std::array<CoveringNeighbour, kMaxTeam> neighbours{};
  std::size_t m = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (j == i) continue;
    neighbours[m++] = CoveringNeighbour{team[j].adf, team[j].reach_m, team[j].turn_rad};
  }
  const Agent& own = team[i];
  assert_status(g_work.prepare(g_task, weights, own.adf, own.reach_m, Span<const CoveringNeighbour>(neighbours.data(), m)),
                Status::ok);
  (void)dfcov::ctrl::coverage_term(g_work, cost, dfcov::ctrl::prepare_adf(own.adf.params, own.adf.pose));
  const PotentialChange change =
      dfcov::ctrl::potential_change(g_work, cost, own.adf.params, own.adf.pose, next, bodies, params);
  if (refined != nullptr) {
    *refined = dfcov::ctrl::refined_interaction(g_work, cost, own.adf.params, own.adf.pose, next, params.coverage_gain);
  }
  return change;
}

struct BoundStats {
  int trials = 0;
  int with_interaction = 0;    // trials whose interaction charge is > 0
  int own_only_violated = 0;   // trials where Δξ > Σ own/β (beyond the rounding allowance)
  double max_ratio = -std::numeric_limits<double>::infinity();  // max (Δξ − Σown)/Σinteraction
  double max_slack_used = -std::numeric_limits<double>::infinity();  // max (Δξ − Σcharged)/|ξ|
  // The same with the refined charge, and how much of the coarse charge it keeps.
  double max_refined_ratio = -std::numeric_limits<double>::infinity();  // max (Δξ − Σown)/Σrefined
  double refined_share_sum = 0.0;  // Σ over trials with a charge of Σrefined/Σinteraction
};

struct CoverageCase {
  TaskKind task;
  ErrorKind error;
  std::int32_t exponent;
  bool with_weights;
};

void check_coverage_bound(const CoverageCase& c, std::uint64_t seed, int trials, BoundStats& stats) {
  Rng rng(seed);
  CostParams cost;
  cost.error_kind = c.error;
  cost.penalty_exponent = c.exponent;
  cost.relative_offset = rng.uniform(0.3, 1.0);
  assert_status(dfcov::ctrl::validate(cost), Status::ok);
  Agent team[kMaxTeam];
  Pose now[kMaxTeam];
  Pose next[kMaxTeam];
  for (int trial = 0; trial < trials; ++trial) {
    // 30 m × 30 m at 0.5 m or 1 m, offset from the origin.
    const GridSpec grid = trial % 2 == 0 ? GridSpec{-2.0, 1.0, 0.5, 60, 60} : GridSpec{-2.0, 1.0, 1.0, 30, 30};
    set_task(grid, c.task, rng.uniform(0.5, 3.0));
    if (c.with_weights) {
      for (std::size_t k = 0; k < grid.cell_count(); ++k) {
        g_weights[k] = rng.chance(0.1) ? 0.0f : static_cast<float>(rng.uniform(0.0, 2.0));
      }
    }
    const Span<const float> weights =
        c.with_weights ? Span<const float>(g_weights.data(), grid.cell_count()) : Span<const float>();
    const std::size_t n = draw_team(rng, grid, team);
    const MoveMode mode = static_cast<MoveMode>(trial % 4);
    draw_moves(rng, team, n, mode, next);
    for (std::size_t i = 0; i < n; ++i) now[i] = team[i].adf.pose;

    const double beta = rng.uniform(0.2, 5.0);
    const DescentParams params{beta, 0.0, CollisionRadii{}};
    double own = 0.0;
    double interaction = 0.0;
    double refined = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double refined_i = 0.0;
      const PotentialChange change =
          agent_charge(cost, weights, team, n, i, next[i], Span<const Vec2>(), params, &refined_i);
      assert_true(std::isfinite(change.own) && std::isfinite(change.interaction));
      assert_true(change.interaction >= 0.0);
      assert_true(change.barrier == 0.0);
      // The refined charge is a tightening: never negative, never above the coarse one.
      assert_true(refined_i >= 0.0);
      if (!(refined_i <= change.interaction * (1.0 + 1e-12) + 1e-300)) {
        fail_msg("refined charge %.17g > coarse %.17g", refined_i, change.interaction);
      }
      own += change.own / beta;
      interaction += change.interaction / beta;
      refined += refined_i / beta;
    }
    const double xi_now = team_xi(grid, cost, weights, team, now, n);
    const double xi_next = team_xi(grid, cost, weights, team, next, n);
    const double truth = xi_next - xi_now;
    const double slack = 1e-9 * std::max(std::fabs(xi_now), std::fabs(xi_next));
    ++stats.trials;
    stats.max_slack_used = std::max(stats.max_slack_used, (truth - (own + interaction)) / std::max(std::fabs(xi_now), 1e-300));
    if (interaction > 0.0) ++stats.with_interaction;
    // The ratio means something only where the charge is above the rounding allowance.
    if (interaction > slack) stats.max_ratio = std::max(stats.max_ratio, (truth - own) / interaction);
    if (refined > slack) stats.max_refined_ratio = std::max(stats.max_refined_ratio, (truth - own) / refined);
    if (interaction > 0.0) stats.refined_share_sum += refined / interaction;
    if (truth > own + slack) ++stats.own_only_violated;
    if (!(truth <= own + refined + slack)) {
      print_error("REFINED BOUND VIOLATED: task %d error %d p %d, grid cell %.17g, mode %d, %zu agents: Δξ %.17g > "
                  "Σown %.17g + Σrefined %.17g (coarse %.17g)\n",
                  static_cast<int>(c.task), static_cast<int>(c.error), c.exponent, grid.cell_m,
                  static_cast<int>(mode), n, truth, own, refined, interaction);
      fail();
    }
    if (!(truth <= own + interaction + slack)) {
      print_error("BOUND VIOLATED: task %d error %d p %d offset %.17g weights %d, grid cell %.17g, β %.17g, mode %d, "
                  "%zu agents: Δξ %.17g > Σown %.17g + Σinteraction %.17g (ξ %.17g)\n",
                  static_cast<int>(c.task), static_cast<int>(c.error), c.exponent, cost.relative_offset,
                  static_cast<int>(c.with_weights), grid.cell_m, beta, static_cast<int>(mode), n, truth, own,
                  interaction, xi_now);
      for (std::size_t i = 0; i < n; ++i) {
        const AdfParams& p = team[i].adf.params;
        print_error("  agent %zu: kind %d A %.17g σ (%.17g, %.17g) w %.17g k %.17g φ %.17g ρ %.17g reach %.17g "
                    "turn %.17g: (%.17g, %.17g, %.17g) → (%.17g, %.17g, %.17g)\n",
                    i, static_cast<int>(p.kind), p.amplitude, p.sigma_x_m, p.sigma_y_m, p.window_sigmas,
                    p.fov_slope_per_m, p.fov_angle_rad, p.radius_m, team[i].reach_m, team[i].turn_rad, now[i].x_m,
                    now[i].y_m, now[i].theta_rad, next[i].x_m, next[i].y_m, next[i].theta_rad);
      }
      fail();
    }
  }
}

void report(const char* what, const BoundStats& s) {
  print_message("%-34s %4d trials (%d with an interaction charge): max (Δξ − Σown)/Σinteraction %.6f, "
                "own-only bound violated in %d, max (Δξ − Σcharged)/ξ %.3g; refined: max (Δξ − Σown)/Σrefined "
                "%.6f, mean Σrefined/Σinteraction %.3f\n",
                what, s.trials, s.with_interaction, s.max_ratio, s.own_only_violated, s.max_slack_used,
                s.max_refined_ratio, s.with_interaction > 0 ? s.refined_share_sum / s.with_interaction : 0.0);
}

BoundStats g_all;

void accumulate(BoundStats& all, const BoundStats& s) {
  all.trials += s.trials;
  all.with_interaction += s.with_interaction;
  all.own_only_violated += s.own_only_violated;
  all.max_ratio = std::max(all.max_ratio, s.max_ratio);
  all.max_slack_used = std::max(all.max_slack_used, s.max_slack_used);
  all.max_refined_ratio = std::max(all.max_refined_ratio, s.max_refined_ratio);
  all.refined_share_sum += s.refined_share_sum;
}

void run_case(const char* name, const CoverageCase& c, std::uint64_t seed, int trials) {
  BoundStats s;
  trials *= kScale;
  check_coverage_bound(c, seed + 1000u * kSeedOffset, trials, s);
  report(name, s);
  accumulate(g_all, s);
  // Most teams have somebody to charge for (70 % are clustered).
  assert_true(s.with_interaction >= trials / 2);
}

void coverage_bound_uniform_absolute_p2(void** /*state*/) {
  run_case("uniform, absolute, p = 2", CoverageCase{TaskKind::uniform, ErrorKind::absolute, 2, false}, 11, 160);
}
void coverage_bound_uniform_absolute_p3(void** /*state*/) {
  run_case("uniform, absolute, p = 3", CoverageCase{TaskKind::uniform, ErrorKind::absolute, 3, false}, 12, 160);
}
void coverage_bound_uniform_relative_p2(void** /*state*/) {
  run_case("uniform, relative, p = 2", CoverageCase{TaskKind::uniform, ErrorKind::relative, 2, false}, 13, 160);
}
void coverage_bound_sinusoid_absolute_p2(void** /*state*/) {
  run_case("sinusoid, absolute, p = 2", CoverageCase{TaskKind::static_density, ErrorKind::absolute, 2, false}, 21, 160);
}
void coverage_bound_sinusoid_absolute_p3(void** /*state*/) {
  run_case("sinusoid, absolute, p = 3", CoverageCase{TaskKind::static_density, ErrorKind::absolute, 3, false}, 22, 160);
}
void coverage_bound_sinusoid_relative_p2(void** /*state*/) {
  run_case("sinusoid, relative, p = 2", CoverageCase{TaskKind::static_density, ErrorKind::relative, 2, false}, 23, 160);
}
void coverage_bound_with_weights(void** /*state*/) {
  run_case("sinusoid, absolute, p = 2, σ weights",
           CoverageCase{TaskKind::static_density, ErrorKind::absolute, 2, true}, 31, 80);
  run_case("uniform, relative, p = 2, σ weights", CoverageCase{TaskKind::uniform, ErrorKind::relative, 2, true}, 32,
           80);
}

// The negative control, over every trial above: dropping the interaction charge must break the
// bound somewhere, and the charge must be needed (ratio > 0) but never exceeded (ratio ≤ 1,
// which the per-trial assertions already enforce).
void own_terms_alone_do_not_bound_the_team(void** /*state*/) {
  report("all cases", g_all);
  assert_true(g_all.trials >= 1000);
  assert_true(g_all.own_only_violated >= 1);
  assert_true(g_all.max_ratio > 0.0);
  assert_true(g_all.max_ratio <= 1.0 + 1e-6);
  assert_true(g_all.max_refined_ratio > 0.0);
  assert_true(g_all.max_refined_ratio <= 1.0 + 1e-6);
  // The refined charge must actually be tighter on these teams, or it would not be worth its pass.
  assert_true(g_all.refined_share_sum / g_all.with_interaction < 0.8);
}

// A deterministic instance of the negative control: two identical isotropic Gaussians side by
// side on an under-covered uniform task, both moving at full speed to the same point. Each
// one's own change assumes the other stays put; together they over-count the gain on the
// shared cells (the mixed difference of the convex f is positive), so Δξ > Σ own, and the
// interaction charge covers the difference.
void two_agents_converging_need_the_interaction_charge(void** /*state*/) {
  const GridSpec grid{0.0, 0.0, 0.5, 60, 60};
  set_task(grid, TaskKind::uniform, 3.0);
  CostParams cost;  // absolute, p = 2
  Agent team[2];
  for (Agent& a : team) {
    a.adf.params.sigma_x_m = a.adf.params.sigma_y_m = 2.0;
    a.adf.params.amplitude = 1.0;
    a.reach_m = 1.0;
    a.turn_rad = 0.0;
  }
  team[0].adf.pose = Pose{13.0, 15.0, 0.0};
  team[1].adf.pose = Pose{17.0, 15.0, 0.0};
  const Pose now[2] = {team[0].adf.pose, team[1].adf.pose};
  const Pose next[2] = {Pose{14.0, 15.0, 0.0}, Pose{16.0, 15.0, 0.0}};
  const DescentParams params{1.0, 0.0, CollisionRadii{}};
  double own = 0.0;
  double interaction = 0.0;
  for (std::size_t i = 0; i < 2; ++i) {
    const PotentialChange c = agent_charge(cost, Span<const float>(), team, 2, i, next[i], Span<const Vec2>(), params);
    own += c.own;
    interaction += c.interaction;
  }
  const double truth = team_xi(grid, cost, Span<const float>(), team, next, 2) -
                       team_xi(grid, cost, Span<const float>(), team, now, 2);
  print_message("converging pair: Δξ %.6g, Σown %.6g, Σinteraction %.6g, ratio %.4f\n", truth, own, interaction,
                (truth - own) / interaction);
  assert_true(truth > own + 1e-6);
  assert_true(truth <= own + interaction);
}

// The charge is tight: N identical agents at one pose, all making the same move, on a task so
// demanding that every cell stays under-covered (absolute error, p = 2: f'' = 2 = L everywhere).
// Then f(D + Nδ) − f(D) − N[f(D + δ) − f(D)] = N(N − 1)δ² at every cell, which is exactly
// Σ_i ½·L·(N − 1)·δ²: the bound holds with equality (up to rounding), so a smaller charge fails.
void charge_is_tight_for_identical_agents(void** /*state*/) {
  const GridSpec grid{-2.0, 1.0, 0.5, 60, 60};
  set_task(grid, TaskKind::uniform, 20.0);  // > 6 agents × A ≤ 3 at any cell
  CostParams cost;  // absolute, p = 2
  Rng rng(99);
  double worst = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = static_cast<std::size_t>(rng.integer(2, static_cast<int>(kMaxTeam)));
    Agent team[kMaxTeam];
    Pose now[kMaxTeam];
    Pose next[kMaxTeam];
    Agent a;
    a.adf.params = random_adf(rng);
    a.adf.pose = Pose{rng.uniform(8.0, 20.0), rng.uniform(10.0, 20.0), rng.angle()};
    a.reach_m = rng.uniform(0.1, 1.5);
    a.turn_rad = rng.uniform(0.0, 1.0);
    const double dir = rng.angle();
    const Pose moved{a.adf.pose.x_m + a.reach_m * std::cos(dir), a.adf.pose.y_m + a.reach_m * std::sin(dir),
                     a.adf.pose.theta_rad + a.turn_rad};
    for (std::size_t i = 0; i < n; ++i) {
      team[i] = a;
      now[i] = a.adf.pose;
      next[i] = moved;
    }
    const DescentParams params{1.0, 0.0, CollisionRadii{}};
    double own = 0.0;
    double interaction = 0.0;
    double refined = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double refined_i = 0.0;
      const PotentialChange c =
          agent_charge(cost, Span<const float>(), team, n, i, next[i], Span<const Vec2>(), params, &refined_i);
      own += c.own;
      interaction += c.interaction;
      refined += refined_i;
    }
    // Every neighbour can change each cell by as much as this agent does, so the refined
    // charge keeps all of it.
    assert_close(refined, interaction, 1e-12 * interaction, 0.0);
    const double xi_now = team_xi(grid, cost, Span<const float>(), team, now, n);
    const double truth = team_xi(grid, cost, Span<const float>(), team, next, n) - xi_now;
    // The charge is well above the rounding allowance 1e-9·ξ, so equality means something.
    assert_true(interaction > 1e2 * 1e-9 * xi_now);
    const double ratio = (truth - own) / interaction;
    worst = std::max(worst, std::fabs(ratio - 1.0));
    assert_close(truth - own, interaction, 1e-9 * xi_now, 0.0);
    assert_true(truth <= own + interaction + 1e-9 * xi_now);
  }
  print_message("identical agents: max |(Δξ − Σown)/Σinteraction − 1| = %.3g (ξ ≈ %.3g)\n", worst,
                team_xi(grid, cost, Span<const float>(), nullptr, nullptr, 0));
}

// ----- the barrier -----

double team_barrier(const CollisionRadii& radii, const Vec2* q, std::size_t n) {
  double v = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i) v += dfcov::ctrl::collision_barrier(radii, (q[i] - q[j]).norm());
    }
  }
  return v;
}

void barrier_bound_holds_for_guarded_moves(void** /*state*/) {
  const CollisionRadii radii{0.5, 1.0};
  const double r_g = radii.safety_m + 0.02 * (radii.detection_m - radii.safety_m);
  const GridSpec grid{0.0, 0.0, 0.5, 24, 24};
  set_task(grid, TaskKind::uniform, 1.0);
  CostParams cost;
  Rng rng(777 + 1000u * kSeedOffset);
  Agent team[kMaxTeam];
  Vec2 q[kMaxTeam];
  Vec2 q_next[kMaxTeam];
  Pose next[kMaxTeam];
  int trials = 0;
  int active = 0;  // trials with a non-zero barrier change
  int at_limit = 0;
  double max_ratio = 0.0;  // max Δv / Σ barrier/γ over trials with Δv > 0
  double min_distance_after = std::numeric_limits<double>::infinity();
  while (trials < 1500 * kScale) {
    const std::size_t n = static_cast<std::size_t>(rng.integer(2, static_cast<int>(kMaxTeam)));
    const double spread = rng.uniform(0.6, 2.0);
    bool ok = true;
    for (std::size_t i = 0; i < n; ++i) {
      q[i] = Vec2(12.0 + rng.uniform(-spread, spread), 12.0 + rng.uniform(-spread, spread));
      for (std::size_t j = 0; j < i; ++j) ok &= (q[i] - q[j]).norm() > r_g + 1e-6;
    }
    if (!ok) continue;
    ++trials;
    const bool extreme = rng.chance(0.5);
    for (std::size_t i = 0; i < n; ++i) {
      team[i].adf.params.kind = AdfKind::polynomial;
      team[i].adf.params.radius_m = 1.0;
      team[i].adf.pose = Pose{q[i].x(), q[i].y(), rng.angle()};
      team[i].reach_m = 0.6;
      team[i].turn_rad = 0.5;
      // A step of up to 0.6 m, aimed at a random other agent half of the time.
      double dir = rng.angle();
      if (rng.chance(0.5)) {
        const std::size_t j = (i + 1 + static_cast<std::size_t>(rng.integer(0, static_cast<int>(n) - 2))) % n;
        const Vec2 to = q[j] - q[i];
        dir = std::atan2(to.y(), to.x()) + rng.uniform(-0.3, 0.3);
      }
      Vec2 step = rng.uniform(0.0, 0.6) * Vec2(std::cos(dir), std::sin(dir));
      // The guard's rule: approach x_ij ≤ 0.45(ρ_ij − r_g) towards every other agent; "extreme"
      // moves use all of it (the largest step the rule allows in that direction).
      double scale = extreme ? 0.6 / std::max(step.norm(), 1e-9) : 1.0;
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i) continue;
        const Vec2 offset = q[j] - q[i];
        const double rho = offset.norm();
        const double approach = step.dot(offset) / rho;
        if (approach > 0.0) scale = std::min(scale, 0.45 * (rho - r_g) / approach);
      }
      if (extreme && scale < 0.6 / std::max(step.norm(), 1e-9)) ++at_limit;
      step *= scale * (1.0 - 1e-12);
      q_next[i] = q[i] + step;
      next[i] = Pose{q_next[i].x(), q_next[i].y(), team[i].adf.pose.theta_rad};
    }
    const double gamma = rng.uniform(0.2, 5.0);
    const DescentParams params{1.0, gamma, radii};
    double charged = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      std::array<Vec2, kMaxTeam> bodies{};
      std::size_t m = 0;
      for (std::size_t j = 0; j < n; ++j) {
        if (j != i) bodies[m++] = q[j];
      }
      const PotentialChange c =
          agent_charge(cost, Span<const float>(), team, n, i, next[i], Span<const Vec2>(bodies.data(), m), params);
      assert_true(std::isfinite(c.barrier));
      charged += c.barrier / gamma;
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < i; ++j) min_distance_after = std::min(min_distance_after, (q_next[i] - q_next[j]).norm());
    }
    const double v_now = team_barrier(radii, q, n);
    const double v_next = team_barrier(radii, q_next, n);
    const double truth = v_next - v_now;
    if (truth != 0.0) ++active;
    if (truth > 0.0 && charged > 0.0) max_ratio = std::max(max_ratio, truth / charged);
    if (!(truth <= charged + 1e-9 * (v_now + v_next) + 1e-12)) {
      print_error("BARRIER BOUND VIOLATED: %zu agents, γ %.17g: Δv %.17g > Σ barrier/γ %.17g\n", n, gamma, truth, charged);
      for (std::size_t i = 0; i < n; ++i) {
        print_error("  agent %zu: (%.17g, %.17g) → (%.17g, %.17g)\n", i, q[i].x(), q[i].y(), q_next[i].x(),
                    q_next[i].y());
      }
      fail();
    }
  }
  print_message("barrier: %d trials (%d change v, %d extreme steps at the guard's limit): max Δv/Σcharged %.12f, "
                "closest pair after the step %.4f m\n",
                trials, active, at_limit, max_ratio, min_distance_after);
  assert_true(min_distance_after > radii.safety_m);
  assert_true(active > trials / 2);
  assert_true(at_limit > 100);
}

// A step that would bring the pair's bound ρ − 2x to r or inside it is never allowed: the
// charge is infinite.
void barrier_charge_is_infinite_past_the_safety_radius(void** /*state*/) {
  const CollisionRadii radii{0.5, 1.0};
  const GridSpec grid{0.0, 0.0, 0.5, 24, 24};
  set_task(grid, TaskKind::uniform, 1.0);
  CostParams cost;
  Agent team[2];
  for (Agent& a : team) {
    a.adf.params.kind = AdfKind::polynomial;
    a.adf.params.radius_m = 1.0;
    a.reach_m = 0.6;
  }
  team[0].adf.pose = Pose{10.0, 10.0, 0.0};
  team[1].adf.pose = Pose{10.8, 10.0, 0.0};
  const Vec2 body[1] = {Vec2(10.8, 10.0)};
  const DescentParams params{1.0, 1.0, radii};
  // ρ = 0.8: an approach of 0.15 leaves ρ − 2x = 0.5 = r.
  const PotentialChange c = agent_charge(cost, Span<const float>(), team, 2, 0, Pose{10.15, 10.0, 0.0},
                                         Span<const Vec2>(body), params);
  assert_true(std::isinf(c.charged()) && c.charged() > 0.0);
  const PotentialChange fine = agent_charge(cost, Span<const float>(), team, 2, 0, Pose{10.1, 10.0, 0.0},
                                            Span<const Vec2>(body), params);
  assert_true(std::isfinite(fine.charged()));
  assert_true(fine.barrier > 0.0);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(coverage_bound_uniform_absolute_p2),
      cmocka_unit_test(coverage_bound_uniform_absolute_p3),
      cmocka_unit_test(coverage_bound_uniform_relative_p2),
      cmocka_unit_test(coverage_bound_sinusoid_absolute_p2),
      cmocka_unit_test(coverage_bound_sinusoid_absolute_p3),
      cmocka_unit_test(coverage_bound_sinusoid_relative_p2),
      cmocka_unit_test(coverage_bound_with_weights),
      cmocka_unit_test(own_terms_alone_do_not_bound_the_team),
      cmocka_unit_test(two_agents_converging_need_the_interaction_charge),
      cmocka_unit_test(charge_is_tight_for_identical_agents),
      cmocka_unit_test(barrier_bound_holds_for_guarded_moves),
      cmocka_unit_test(barrier_charge_is_infinite_past_the_safety_radius),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
