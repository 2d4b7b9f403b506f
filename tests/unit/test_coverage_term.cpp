// The coverage term (docs/framework.md §4, thesis (1.28), (2.24)–(2.27)): ∂ξ/∂p_i computed by
// coverage_term() over agent i's window from a partial cTDF, against
//   * central finite differences of the global ξ = total_cost(accumulate_adf(team)) over the
//     whole grid, for every task kind, both error kinds and p = 2, 3, alone and with neighbours;
//   * finite differences of an untruncated ξ (no windows at all), to bound the effect of the
//     window truncation;
//   * the centralised gradient computed from the global coverage map (decentralised = centralised);
// and the identity xi_local = ξ when σ vanishes outside the window.
//
// Tolerances. The global ξ of the library is itself built from the same windows, so both sides
// are the same function of p_i and agree to finite-difference accuracy, provided the stencil
// neither moves a window edge across a cell centre (ξ jumps there) nor carries a cell across
// e = 0 (f = max(0, e)^p has a kink in f'' there for p = 2, which makes any stencil only
// O(h)). Both are detected and such poses redrawn (a few %). Steep field-of-view borders
// under the relative error make ξ''' reach 10⁵, so a second-order stencil would need h ≈ 1e-6;
// the fourth-order one with h = 1e-5 m / 1e-5 rad leaves rounding ≈ 1.5·ε·ξ/h as the only
// error. We allow per component
//   1e-6·‖∂ξ/∂p‖ + 1e-7 + 50·ε·ξ/h
// (ξ reaches 10⁴ with relative errors and p = 3; observed errors are below 1e-8·‖∂ξ/∂p‖).
// Against the untruncated ξ the only difference is the mass of the ADFs outside
// their windows, ≈ exp(−w²/2): with w = 6 (1.5e-8) we allow 1e-5·‖∂ξ/∂p‖ + 1e-5; with the
// default w = 4 (3.4e-4) we allow 1e-2·‖∂ξ/∂p‖ + 1e-2 (observed ≈ 2e-3·‖∂ξ/∂p‖).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/decide/coverage_term.hpp"
#include "dfcov/controller/task/cost.hpp"
#include "dfcov/controller/task/task_field.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {
// Large (the work area of a tick): static, like the controllers of the other tests.
dfcov::ctrl::WorkArea g_work;

using dfcov::Box;
using dfcov::CellWindow;
using dfcov::GridSpec;
using dfcov::kPi;
using dfcov::Pose;
using dfcov::Span;
using dfcov::Status;
using dfcov::Vec2;
using dfcov::Vec3;
using dfcov::ctrl::AdfKind;
using dfcov::ctrl::AdfParams;
using dfcov::ctrl::CostParams;
using dfcov::ctrl::CoverageTerm;
using dfcov::ctrl::ErrorKind;
using dfcov::ctrl::PlacedAdf;
using dfcov::ctrl::TaskField;
using dfcov::ctrl::TaskKind;
using dfcov::ctrl::TaskSpec;
using dfcov::ctrl::kMaxMapCells;
using dfcov::test::Rng;

constexpr std::size_t kMaxTeam = 12;

// Large state lives in static storage (a TaskField holds a full-map raster).
TaskField g_task;
std::array<double, kMaxMapCells> g_coverage;
std::array<float, kMaxMapCells> g_weights;

// 30 m × 28 m at 0.5 m, offset from the origin so that world and cell coordinates differ.
GridSpec small_grid() { return GridSpec{-3.0, -2.0, 0.5, 60, 56}; }

Span<const float> weights_view(const GridSpec& grid) {
  return Span<const float>(g_weights.data(), grid.cell_count());
}

void set_task(const GridSpec& grid, TaskKind kind) {
  assert_status(g_task.configure(grid), Status::ok);
  TaskSpec spec;
  spec.kind = kind;
  if (kind == TaskKind::uniform) spec.uniform_level = 1.0;
  if (kind == TaskKind::target_assignment) {
    // The thesis' targets (§11): (10, 10) and (20, 20), Gaussian descriptors A = 5, σ = 5.
    dfcov::ctrl::Target t;
    t.descriptor.amplitude = 5.0;
    t.descriptor.sigma_x_m = 5.0;
    t.descriptor.sigma_y_m = 5.0;
    t.x_m = 10.0;
    t.y_m = 10.0;
    assert_status(spec.targets.push_back(t), Status::ok);
    t.x_m = 20.0;
    t.y_m = 20.0;
    assert_status(spec.targets.push_back(t), Status::ok);
  }
  assert_status(g_task.set_task(spec), Status::ok);  // static: the (1.35) sinusoid by default
  assert_true(g_task.ready());
}

AdfParams random_adf(Rng& rng, double window_sigmas) {
  AdfParams p;
  p.amplitude = rng.uniform(0.5, 3.0);
  p.window_sigmas = window_sigmas;
  switch (rng.integer(0, 3)) {
    case 0:
      p.kind = AdfKind::gaussian;
      p.sigma_x_m = p.sigma_y_m = rng.uniform(1.5, 3.0);
      break;
    case 1:
      p.kind = AdfKind::gaussian;
      p.sigma_x_m = rng.uniform(1.5, 3.0);
      p.sigma_y_m = rng.uniform(1.0, 3.0);
      break;
    case 2:
      p.kind = AdfKind::field_of_view;
      p.sigma_x_m = p.sigma_y_m = rng.uniform(1.5, 3.0);
      p.fov_slope_per_m = rng.uniform(1.0, 3.0);
      p.fov_angle_rad = rng.uniform(kPi / 3.0, kPi);
      break;
    default:
      p.kind = AdfKind::polynomial;
      p.radius_m = rng.uniform(2.0, 6.0);
      break;
  }
  return p;
}

// ξ of the library's own global pipeline: accumulate every ADF over its window, then total_cost.
double global_xi(const GridSpec& grid, const CostParams& cost, Span<const float> weights,
                 const PlacedAdf* team, std::size_t n) {
  std::fill(g_coverage.begin(), g_coverage.begin() + static_cast<std::ptrdiff_t>(grid.cell_count()), 0.0);
  Span<double> coverage(g_coverage.data(), grid.cell_count());
  for (std::size_t j = 0; j < n; ++j) dfcov::ctrl::accumulate_adf(grid, team[j], coverage);
  return dfcov::ctrl::total_cost(g_task, cost, Span<const double>(g_coverage.data(), grid.cell_count()),
                                 weights);
}

// ξ with no window at all: every ADF evaluated at every cell (the quantity the windows approximate).
double untruncated_xi(const GridSpec& grid, const CostParams& cost, const PlacedAdf* team, std::size_t n) {
  double sum = 0.0;
  for (std::int32_t row = 0; row < grid.rows; ++row) {
    for (std::int32_t col = 0; col < grid.cols; ++col) {
      const Vec2 q = grid.cell_centre(col, row);
      double d = 0.0;
      for (std::size_t j = 0; j < n; ++j) d += dfcov::ctrl::adf_value(team[j].params, team[j].pose, q);
      sum += dfcov::ctrl::cell_cost(cost, g_task.desired(grid.index(col, row), q), d).cost;
    }
  }
  return sum * grid.cell_area_m2();
}

bool same_window(const CellWindow& a, const CellWindow& b) {
  return a.same_cells(b);
}

// True when moving the agent by ±h in x and in y changes no cell of its window.
bool stencil_keeps_window(const GridSpec& grid, const PlacedAdf& adf, double h_m) {
  const CellWindow w = grid.window_of(dfcov::ctrl::adf_window(adf.params, adf.pose));
  for (int axis = 0; axis < 2; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      Pose p = adf.pose;
      (axis == 0 ? p.x_m : p.y_m) += sign * h_m;
      if (!same_window(w, grid.window_of(dfcov::ctrl::adf_window(adf.params, p)))) return false;
    }
  }
  return true;
}

// Coverage of the whole team with agent 0 at `pose`, into `out`.
void team_coverage(const GridSpec& grid, const PlacedAdf* team, std::size_t n, const Pose& pose,
                   std::array<double, kMaxMapCells>& out) {
  std::fill(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(grid.cell_count()), 0.0);
  for (std::size_t j = 0; j < n; ++j) {
    PlacedAdf adf = team[j];
    if (j == 0) adf.pose = pose;
    dfcov::ctrl::accumulate_adf(grid, adf, Span<double>(out.data(), grid.cell_count()));
  }
}

std::array<double, kMaxMapCells> g_coverage_minus;
std::array<double, kMaxMapCells> g_coverage_plus;

// True when no cell changes between e > 0 and e ≤ 0 across any stencil p ± h of agent 0.
// Only cells of agent 0's window can change (the stencil keeps the window, checked first).
bool stencil_avoids_kinks(const GridSpec& grid, const CostParams& cost, const PlacedAdf* team,
                          std::size_t n, double h_m, double h_rad) {
  const CellWindow w = grid.window_of(dfcov::ctrl::adf_window(team[0].params, team[0].pose));
  for (int axis = 0; axis < 3; ++axis) {
    Pose minus = team[0].pose;
    Pose plus = team[0].pose;
    double& lo = axis == 0 ? minus.x_m : axis == 1 ? minus.y_m : minus.theta_rad;
    double& hi = axis == 0 ? plus.x_m : axis == 1 ? plus.y_m : plus.theta_rad;
    const double h = axis == 2 ? h_rad : h_m;
    lo -= h;
    hi += h;
    team_coverage(grid, team, n, minus, g_coverage_minus);
    team_coverage(grid, team, n, plus, g_coverage_plus);
    for (std::int32_t row = w.row_begin; row < w.row_end; ++row) {
      for (std::int32_t col = w.col_begin; col < w.col_end; ++col) {
        const std::size_t cell = grid.index(col, row);
        const double desired = g_task.desired(cell, grid.cell_centre(col, row));
        const bool active_minus = dfcov::ctrl::cell_cost(cost, desired, g_coverage_minus[cell]).dcost_dcoverage != 0.0;
        const bool active_plus = dfcov::ctrl::cell_cost(cost, desired, g_coverage_plus[cell]).dcost_dcoverage != 0.0;
        if (active_minus != active_plus) return false;
      }
    }
  }
  return true;
}

// Draws a team: agent 0 anywhere on the map (windows may be clipped by the map edges) and up to
// `neighbours` agents within ±6 m of it, so their windows overlap agent 0's.
std::size_t draw_team(Rng& rng, const GridSpec& grid, std::size_t neighbours, double window_sigmas,
                      PlacedAdf* team) {
  const Box b = grid.bounds();
  team[0].params = random_adf(rng, window_sigmas);
  team[0].pose = Pose{rng.uniform(b.min_x_m, b.max_x_m), rng.uniform(b.min_y_m, b.max_y_m), rng.angle()};
  for (std::size_t j = 1; j <= neighbours; ++j) {
    team[j].params = random_adf(rng, window_sigmas);
    team[j].pose = Pose{team[0].pose.x_m + rng.uniform(-6.0, 6.0), team[0].pose.y_m + rng.uniform(-6.0, 6.0),
                        rng.angle()};
  }
  return neighbours + 1;
}

struct Case {
  TaskKind task;
  ErrorKind error;
  std::int32_t exponent;
  bool with_neighbours;
  bool with_weights;
};

void check_against_global_fd(const Case& c, std::uint64_t seed, int poses) {
  const GridSpec grid = small_grid();
  set_task(grid, c.task);
  CostParams cost;
  cost.error_kind = c.error;
  cost.relative_offset = 0.5;
  cost.penalty_exponent = c.exponent;
  assert_status(dfcov::ctrl::validate(cost), Status::ok);
  Rng rng(seed);
  if (c.with_weights) {
    // σ in [0, 1] with a tenth of the cells marked as obstacles (σ = 0).
    for (std::size_t i = 0; i < grid.cell_count(); ++i) {
      g_weights[i] = rng.chance(0.1) ? 0.0f : static_cast<float>(rng.uniform(0.0, 1.0));
    }
  }
  const Span<const float> weights = c.with_weights ? weights_view(grid) : Span<const float>();

  const double h_m = 1e-5;
  const double h_rad = 1e-5;
  int checked = 0;
  int redrawn = 0;
  int nonzero = 0;
  PlacedAdf team[kMaxTeam];
  while (checked < poses) {
    const std::size_t n = draw_team(rng, grid, c.with_neighbours ? static_cast<std::size_t>(rng.integer(1, 4)) : 0,
                                    4.0, team);
    // The fourth-order stencil reaches p ± 2h.
    if (!stencil_keeps_window(grid, team[0], 2.0 * h_m) ||
        !stencil_avoids_kinks(grid, cost, team, n, 2.0 * h_m, 2.0 * h_rad)) {
      ++redrawn;
      continue;
    }
    ++checked;
    const CoverageTerm term = dfcov::ctrl::coverage_term(g_task, cost, weights, team[0],
                                                         Span<const PlacedAdf>(team + 1, n - 1), g_work);
    const Vec3 fd = dfcov::test::pose_gradient_fd(
        [&](const Pose& p) {
          PlacedAdf moved[kMaxTeam];
          std::copy(team, team + n, moved);
          moved[0].pose = p;
          return global_xi(grid, cost, weights, moved, n);
        },
        team[0].pose, h_m, h_rad, 4);
    const double xi = global_xi(grid, cost, weights, team, n);
    const double abs_tol = 1e-7 + 50.0 * std::numeric_limits<double>::epsilon() * xi / h_m;
    if (!dfcov::test::vec_is_close(term.gradient, fd, abs_tol, 1e-6)) {
      print_error("xi %g task %d error %d p %d, %zu agents, agent 0 at (%.17g, %.17g, %.17g) kind %d\n",
                  xi, static_cast<int>(c.task), static_cast<int>(c.error), c.exponent, n, team[0].pose.x_m,
                  team[0].pose.y_m, team[0].pose.theta_rad, static_cast<int>(team[0].params.kind));
      assert_vec_close(term.gradient, fd, abs_tol, 1e-6);
    }
    if (term.gradient.norm() > 1e-3) ++nonzero;
  }
  // Window edges and kinks are met by ≈ 1 % of the stencils: redraws must stay rare.
  assert_true(redrawn <= poses / 4);
  // The comparison must have had something to compare: most gradients are far from zero.
  assert_true(nonzero >= poses / 2);
}

void gradient_matches_global_cost_uniform(void** /*state*/) {
  std::uint64_t seed = 1000;
  for (ErrorKind e : {ErrorKind::absolute, ErrorKind::relative}) {
    for (std::int32_t p : {2, 3}) {
      for (bool nb : {false, true}) check_against_global_fd(Case{TaskKind::uniform, e, p, nb, false}, ++seed, 12);
    }
  }
}

void gradient_matches_global_cost_static_sinusoid(void** /*state*/) {
  std::uint64_t seed = 2000;
  for (ErrorKind e : {ErrorKind::absolute, ErrorKind::relative}) {
    for (std::int32_t p : {2, 3}) {
      for (bool nb : {false, true}) {
        check_against_global_fd(Case{TaskKind::static_density, e, p, nb, false}, ++seed, 12);
      }
    }
  }
}

void gradient_matches_global_cost_targets(void** /*state*/) {
  std::uint64_t seed = 3000;
  for (ErrorKind e : {ErrorKind::absolute, ErrorKind::relative}) {
    for (std::int32_t p : {2, 3}) {
      for (bool nb : {false, true}) {
        check_against_global_fd(Case{TaskKind::target_assignment, e, p, nb, false}, ++seed, 12);
      }
    }
  }
}

// σ(q) enters both sides as a per-cell weight; zeros (obstacles) drop cells entirely.
void gradient_matches_global_cost_with_weights(void** /*state*/) {
  check_against_global_fd(Case{TaskKind::static_density, ErrorKind::absolute, 2, true, true}, 4001, 12);
  check_against_global_fd(Case{TaskKind::target_assignment, ErrorKind::relative, 3, true, true}, 4002, 12);
}

// Against ξ without windows: the windowed gradient differs only by the ADF mass outside the
// windows. Gaussian-family ADFs only (the polynomial window is exact).
void check_truncation(double window_sigmas, double tol, std::uint64_t seed, int poses) {
  const GridSpec grid = small_grid();
  set_task(grid, TaskKind::static_density);
  CostParams cost;  // absolute, p = 2: the thesis' f = max(0, e)²
  Rng rng(seed);
  PlacedAdf team[kMaxTeam];
  int checked = 0;
  while (checked < poses) {
    const std::size_t n = draw_team(rng, grid, 2, window_sigmas, team);
    bool gaussian_family = true;
    for (std::size_t j = 0; j < n; ++j) gaussian_family &= team[j].params.kind != AdfKind::polynomial;
    if (!gaussian_family) continue;
    ++checked;
    const CoverageTerm term = dfcov::ctrl::coverage_term(g_task, cost, Span<const float>(), team[0],
                                                         Span<const PlacedAdf>(team + 1, n - 1), g_work);
    const Vec3 fd = dfcov::test::pose_gradient_fd(
        [&](const Pose& p) {
          PlacedAdf moved[kMaxTeam];
          std::copy(team, team + n, moved);
          moved[0].pose = p;
          return untruncated_xi(grid, cost, moved, n);
        },
        team[0].pose, 1e-5, 1e-5);
    assert_vec_close(term.gradient, fd, tol, tol);
  }
}

void gradient_matches_untruncated_cost(void** /*state*/) {
  // Observed: w = 6 differs by ≈ 1.5e-7·‖∂ξ/∂p‖, w = 4 by ≈ 2e-3·‖∂ξ/∂p‖ (the default window
  // costs the gradient about 0.2 %).
  check_truncation(6.0, 1e-5, 5001, 8);
  check_truncation(4.0, 1e-2, 5002, 8);
}

// Overlap rule of the test itself (not the library's): two windows overlap when their boxes do.
bool windows_overlap(const PlacedAdf& a, const PlacedAdf& b) {
  return dfcov::ctrl::adf_window(a.params, a.pose).overlaps(dfcov::ctrl::adf_window(b.params, b.pose));
}

// (2.26)–(2.27): agent i, knowing only the neighbours whose windows overlap its own, gets the
// centralised gradient: the one computed from the global coverage of the whole team.
void decentralised_equals_centralised(void** /*state*/) {
  const GridSpec grid{0.0, 0.0, 0.5, 120, 120};  // 60 m × 60 m, so some windows are disjoint
  Rng rng(6001);
  int strict_subsets = 0;
  for (TaskKind kind : {TaskKind::uniform, TaskKind::static_density, TaskKind::target_assignment}) {
    set_task(grid, kind);
    for (std::int32_t p : {2, 3}) {
      CostParams cost;
      cost.penalty_exponent = p;
      cost.error_kind = p == 2 ? ErrorKind::absolute : ErrorKind::relative;
      cost.relative_offset = 0.5;  // with c = 1, d* = 1 gives e_r ≤ 0 everywhere: no cost
      PlacedAdf team[kMaxTeam];
      const std::size_t n = 10;
      for (std::size_t j = 0; j < n; ++j) {
        team[j].params = random_adf(rng, 4.0);
        team[j].pose = Pose{rng.uniform(0.0, 60.0), rng.uniform(0.0, 60.0), rng.angle()};
      }
      // The centralised view: one coverage map of the whole team.
      std::fill(g_coverage.begin(), g_coverage.begin() + static_cast<std::ptrdiff_t>(grid.cell_count()), 0.0);
      for (std::size_t j = 0; j < n; ++j) {
        dfcov::ctrl::accumulate_adf(grid, team[j], Span<double>(g_coverage.data(), grid.cell_count()));
      }
      for (std::size_t i = 0; i < n; ++i) {
        PlacedAdf everyone[kMaxTeam];
        PlacedAdf overlapping[kMaxTeam];
        std::size_t n_all = 0;
        std::size_t n_overlap = 0;
        for (std::size_t j = 0; j < n; ++j) {
          if (j == i) continue;
          everyone[n_all++] = team[j];
          if (windows_overlap(team[i], team[j])) overlapping[n_overlap++] = team[j];
        }
        if (n_overlap < n_all) ++strict_subsets;
        const CoverageTerm all = dfcov::ctrl::coverage_term(g_task, cost, Span<const float>(), team[i],
                                                            Span<const PlacedAdf>(everyone, n_all), g_work);
        const CoverageTerm local = dfcov::ctrl::coverage_term(g_task, cost, Span<const float>(), team[i],
                                                              Span<const PlacedAdf>(overlapping, n_overlap), g_work);
        assert_int_equal(all.neighbours_overlapping, n_overlap);
        assert_int_equal(local.neighbours_overlapping, n_overlap);
        assert_vec_close(local.gradient, all.gradient, 1e-300, 1e-12);
        assert_close(local.xi_local, all.xi_local, 1e-300, 1e-12);
        // Neighbour order must not matter either (beyond rounding).
        std::reverse(overlapping, overlapping + n_overlap);
        const CoverageTerm reversed = dfcov::ctrl::coverage_term(g_task, cost, Span<const float>(), team[i],
                                                                 Span<const PlacedAdf>(overlapping, n_overlap), g_work);
        assert_vec_close(reversed.gradient, all.gradient, 1e-300, 1e-12);

        // Centralised: −∫ f'(e) ∂d_i/∂p_i σ dq over agent i's window, with e from the global map.
        const CellWindow w = grid.window_of(dfcov::ctrl::adf_window(team[i].params, team[i].pose));
        Vec3 central = Vec3::Zero();
        double xi_window = 0.0;
        for (std::int32_t row = w.row_begin; row < w.row_end; ++row) {
          for (std::int32_t col = w.col_begin; col < w.col_end; ++col) {
            const std::size_t cell = grid.index(col, row);
            const Vec2 q = grid.cell_centre(col, row);
            const dfcov::ctrl::CellCost cc = dfcov::ctrl::cell_cost(cost, g_task.desired(cell, q), g_coverage[cell]);
            central += cc.dcost_dcoverage * dfcov::ctrl::adf_sample(team[i].params, team[i].pose, q).gradient;
            xi_window += cc.cost;
          }
        }
        central *= grid.cell_area_m2();
        xi_window *= grid.cell_area_m2();
        assert_int_equal(all.cells, w.cell_count());
        assert_vec_close(all.gradient, central, 1e-300, 1e-12);
        assert_close(all.xi_local, xi_window, 1e-300, 1e-12);
      }
    }
  }
  // The test is only meaningful if some agents really had neighbours they could ignore.
  assert_true(strict_subsets >= 20);
}

// The partial cTDF must include a neighbour on exactly the cells where accumulate_adf puts it,
// or local and global ξ no longer agree cell by cell. LIBRARY BUG at 2f5cb06 (reported; this
// test fails until it is fixed): accumulate_adf takes the cells of GridSpec::window_of(box),
// computed with ceil/floor of (edge − origin)/cell − ½, while coverage_term compares the cell
// centre with the box edges directly (PreparedAdf::window_contains). When an edge falls on a
// cell centre the two round differently: here (origin −1.3 m, 0.1 m cells, an ordinary
// neighbour position x = 3.05 m, σ = 1, w = 4) the neighbour's window ends at 7.05 m, the centre
// of column 83; window_of leaves column 83 out, the direct comparison puts it in, so the agent's
// partial cTDF holds the neighbour's value (≈ A·e⁻⁸) on that column and its ξ and gradient are no
// longer the centralised ones. Fix: keep the CellWindow of each overlapping neighbour and test
// integer column/row ranges.
void window_edge_on_a_cell_centre_counts_the_same_cells(void** /*state*/) {
  const GridSpec grid{-1.3, 0.7, 0.1, 200, 200};
  set_task(grid, TaskKind::uniform);
  PlacedAdf team[2];
  for (PlacedAdf& a : team) {
    a.params.kind = AdfKind::gaussian;
    a.params.amplitude = 2.0;
    a.params.sigma_x_m = a.params.sigma_y_m = 1.0;
    a.params.window_sigmas = 4.0;
  }
  team[0].pose = Pose{7.0, 10.7, 0.0};
  // The premise: the neighbour's window edge is exactly column 83's centre, as this machine
  // computes that centre (aarch64 fuses the multiply-add of cell_centre, x86-64 does not), so
  // whether window_of takes column 83 is decided by rounding alone.
  const double edge_x = grid.cell_centre(83, 0).x();
  team[1].pose = Pose{edge_x - 4.0, 10.7, 0.0};  // exact: Sterbenz, and 4σ = 4 m
  const Box box = dfcov::ctrl::adf_window(team[1].params, team[1].pose);
  assert_true(box.max_x_m == edge_x);

  CostParams cost;
  std::fill(g_coverage.begin(), g_coverage.begin() + static_cast<std::ptrdiff_t>(grid.cell_count()), 0.0);
  for (const PlacedAdf& a : team) dfcov::ctrl::accumulate_adf(grid, a, Span<double>(g_coverage.data(), grid.cell_count()));
  const CellWindow w = grid.window_of(dfcov::ctrl::adf_window(team[0].params, team[0].pose));
  Vec3 central = Vec3::Zero();
  double xi_window = 0.0;
  for (std::int32_t row = w.row_begin; row < w.row_end; ++row) {
    for (std::int32_t col = w.col_begin; col < w.col_end; ++col) {
      const std::size_t cell = grid.index(col, row);
      const Vec2 q = grid.cell_centre(col, row);
      const dfcov::ctrl::CellCost cc = dfcov::ctrl::cell_cost(cost, g_task.desired(cell, q), g_coverage[cell]);
      central += cc.dcost_dcoverage * dfcov::ctrl::adf_sample(team[0].params, team[0].pose, q).gradient;
      xi_window += cc.cost;
    }
  }
  central *= grid.cell_area_m2();
  xi_window *= grid.cell_area_m2();
  const CoverageTerm term = dfcov::ctrl::coverage_term(g_task, cost, Span<const float>(), team[0],
                                                       Span<const PlacedAdf>(team + 1, 1), g_work);
  assert_close(term.xi_local, xi_window, 1e-300, 1e-12);
  assert_vec_close(term.gradient, central, 1e-300, 1e-12);
}

// xi_local integrates f(e)σ over the window only, so it equals the global ξ exactly when
// σ = 0 everywhere outside the window, and when the window covers the whole map.
void xi_local_equals_total_cost_when_window_covers_all_cost(void** /*state*/) {
  Rng rng(7001);
  const GridSpec grid = small_grid();
  for (TaskKind kind : {TaskKind::uniform, TaskKind::static_density, TaskKind::target_assignment}) {
    set_task(grid, kind);
    for (int trial = 0; trial < 10; ++trial) {
      CostParams cost;
      cost.penalty_exponent = rng.integer(2, 3);
      cost.error_kind = rng.chance(0.5) ? ErrorKind::absolute : ErrorKind::relative;
      cost.relative_offset = 0.5;
      PlacedAdf team[kMaxTeam];
      const std::size_t n = draw_team(rng, grid, 3, 4.0, team);
      const CellWindow w = grid.window_of(dfcov::ctrl::adf_window(team[0].params, team[0].pose));
      for (std::int32_t row = 0; row < grid.rows; ++row) {
        for (std::int32_t col = 0; col < grid.cols; ++col) {
          const bool inside = col >= w.col_begin && col < w.col_end && row >= w.row_begin && row < w.row_end;
          g_weights[grid.index(col, row)] = inside ? static_cast<float>(rng.uniform(0.0, 2.0)) : 0.0f;
        }
      }
      const CoverageTerm term = dfcov::ctrl::coverage_term(g_task, cost, weights_view(grid), team[0],
                                                           Span<const PlacedAdf>(team + 1, n - 1), g_work);
      assert_true(term.xi_local > 0.0);
      assert_close(term.xi_local, global_xi(grid, cost, weights_view(grid), team, n), 1e-300, 1e-12);
    }
  }
  // A map smaller than the window (10 m × 8 m against ±12 m): every cell is in it.
  const GridSpec tiny{5.0, 5.0, 0.5, 20, 16};
  set_task(tiny, TaskKind::static_density);
  PlacedAdf team[2];
  team[0].params.sigma_x_m = team[0].params.sigma_y_m = 3.0;
  team[0].params.amplitude = 3.0;
  team[0].pose = Pose{9.0, 8.0, 0.4};
  team[1] = team[0];
  team[1].pose = Pose{12.0, 11.0, -1.0};
  CostParams cost;
  const CoverageTerm term = dfcov::ctrl::coverage_term(g_task, cost, Span<const float>(), team[0],
                                                       Span<const PlacedAdf>(team + 1, 1), g_work);
  assert_int_equal(term.cells, tiny.cell_count());
  assert_close(term.xi_local, global_xi(tiny, cost, Span<const float>(), team, 2), 1e-300, 1e-12);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(gradient_matches_global_cost_uniform),
      cmocka_unit_test(gradient_matches_global_cost_static_sinusoid),
      cmocka_unit_test(gradient_matches_global_cost_targets),
      cmocka_unit_test(gradient_matches_global_cost_with_weights),
      cmocka_unit_test(gradient_matches_untruncated_cost),
      cmocka_unit_test(decentralised_equals_centralised),
      cmocka_unit_test(window_edge_on_a_cell_centre_counts_the_same_cells),
      cmocka_unit_test(xi_local_equals_total_cost_when_window_covers_all_cost),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
