// The row evaluator AdfRaster (adf_raster.hpp) against the straightforward per-cell evaluation
// adf_value (one exp per cell), cell by cell, for many random placements of every ADF kind:
//   * isotropic Gaussian (separable), rotated anisotropic Gaussian (the row recurrence, σx ≠ σy
//     with ratios up to 5, any θ), field of view (separable logistic factors, k from 0.5 to 10,
//     φ from 30° to 360°, and k up to 60 near the separable form's overflow limit), a field of
//     view with very steep borders (k = 200, the cell-by-cell fallback), polynomial;
//   * windows clipped by the map edge (poses near and beyond it) and by a region;
//   * the gradient factors f1, f2 of values_and_factors: the logistic complements 1 − s1, 1 − s2
//     computed directly from u1, u2 (field of view) and −4A(‖Δ‖² − ρ²)/ρ⁴ (polynomial);
//   * add_adf and accumulate_adf against accumulating adf_value, also for a window too wide for
//     the row kernel (fits() false: accumulate_adf falls back to adf_value cell by cell);
//   * adf_period_bound: |d(p') − d(p)| ≤ b at every cell of the window-truncated ADF for random
//     admissible moves (|q' − q| ≤ reach, |θ' − θ| ≤ turn), including full-reach moves that carry
//     cell centres across the window edge.
//
// Tolerances. Per cell |raster − adf_value| ≤ 1e-12·|adf_value| + 1e-300·A (relative 1e-12,
// absolute floor 1e-300 times the amplitude). Both sides compute the same real number with
// different roundings: the separable forms round an exponent of at most ~700 (beyond that the
// value is under the floor) to a relative ~700·ε ≈ 1.6e-13 (observed ≤ 1.8e-13); the anisotropic
// recurrence walks up to m = 126 cells from the row's peak, and the rounding of its step ratio
// K = e^(−a·h²) compounds to at most ≈ m²/2·ε/2 ≈ 8.8e-13 at the far end of the widest window
// that fits (observed: 3.2e-13 over the random placements, 6.7e-13 for the 127-cell windows of
// raster_special_placements, 7.9e-13 in a longer search of 9,000 such windows; 2.2e-13 over
// 3,000 default ±4σ windows of σ ≤ 3 m at 0.5 m). The floor only covers values that have
// underflowed. The polynomial rounds ‖Δ‖² − ρ², which cancels at the rim of the disc: there we
// also allow an absolute 8ε·A·|‖Δ‖² − ρ²|/ρ² (= 8ε·√(A·d)), a few ulps of the gap itself. The
// factors of the field of view are compared at 1e-12 relative + 1e-300 absolute (observed
// ≤ 9e-14); values and values_and_factors must give the same values to 4ε. The period bound is
// an inequality that holds exactly in real arithmetic: the check allows b·(1 + 1e-12) + 1e-14·A.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/adf/adf_raster.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Box;
using dfcov::CellWindow;
using dfcov::GridSpec;
using dfcov::kPi;
using dfcov::Pose;
using dfcov::Span;
using dfcov::Status;
using dfcov::Vec2;
using dfcov::ctrl::AdfKind;
using dfcov::ctrl::AdfParams;
using dfcov::ctrl::AdfRaster;
using dfcov::ctrl::CellBuffer;
using dfcov::ctrl::kMaxMapCells;
using dfcov::ctrl::kMaxWindowSideCells;
using dfcov::ctrl::PlacedAdf;
using dfcov::ctrl::PreparedAdf;
using dfcov::ctrl::RowFactors;
using dfcov::test::Rng;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kRelTol = 1e-12;
constexpr double kAbsFloor = 1e-300;  // × A

std::array<double, kMaxMapCells> g_map;
std::array<double, kMaxMapCells> g_expected;
std::array<double, kMaxMapCells> g_tolerance;

enum class Shape { isotropic, anisotropic, fov, fov_near_limit, fov_steep, polynomial };
constexpr Shape kShapes[] = {Shape::isotropic,      Shape::anisotropic, Shape::fov,
                             Shape::fov_near_limit, Shape::fov_steep,   Shape::polynomial};
const char* shape_name(Shape s) {
  switch (s) {
    case Shape::isotropic: return "isotropic Gaussian";
    case Shape::anisotropic: return "anisotropic Gaussian";
    case Shape::fov: return "field of view";
    case Shape::fov_near_limit: return "field of view, k 10..60";
    case Shape::fov_steep: return "field of view, k = 200";
    case Shape::polynomial: return "polynomial";
  }
  return "?";
}

// Grids of 0.5 m, 1 m and 0.25 m cells, offset from the origin.
GridSpec grid_number(int i) {
  switch (i % 3) {
    case 0: return GridSpec{-3.0, -2.0, 0.5, 60, 56};
    case 1: return GridSpec{1.0, -4.0, 1.0, 30, 31};
    default: return GridSpec{0.25, 0.5, 0.25, 120, 112};
  }
}

// The largest window half-width (m) whose window stays within kMaxWindowSideCells cells.
double max_half_m(const GridSpec& grid) { return 0.5 * static_cast<double>(kMaxWindowSideCells - 2) * grid.cell_m; }

AdfParams random_params(Rng& rng, Shape shape, const GridSpec& grid) {
  AdfParams p;
  p.amplitude = std::pow(10.0, rng.uniform(-1.0, 1.0));
  const double limit = max_half_m(grid);
  auto window_sigmas = [&](double sigma) {
    // Mostly the default 4σ; else any w in [1, 10] that fits.
    const double w_max = std::min(10.0, limit / sigma);
    return rng.chance(0.5) ? std::min(4.0, w_max) : rng.uniform(1.0, w_max);
  };
  switch (shape) {
    case Shape::isotropic:
      p.kind = AdfKind::gaussian;
      p.sigma_x_m = p.sigma_y_m = rng.uniform(0.3, 4.0);
      p.window_sigmas = window_sigmas(p.sigma_x_m);
      break;
    case Shape::anisotropic: {
      p.kind = AdfKind::gaussian;
      const double big = rng.uniform(0.8, 4.0);
      const double ratio = rng.chance(0.3) ? 5.0 : rng.uniform(1.05, 5.0);
      p.sigma_x_m = big;
      p.sigma_y_m = big / ratio;
      if (rng.chance(0.5)) std::swap(p.sigma_x_m, p.sigma_y_m);
      p.window_sigmas = window_sigmas(big);
      break;
    }
    case Shape::fov:
    case Shape::fov_near_limit:
    case Shape::fov_steep:
      p.kind = AdfKind::field_of_view;
      p.sigma_x_m = p.sigma_y_m = rng.uniform(0.5, 3.0);
      p.fov_slope_per_m = shape == Shape::fov ? rng.uniform(0.5, 10.0)
                          : shape == Shape::fov_near_limit ? rng.uniform(10.0, 60.0)
                                                           : 200.0;
      p.fov_angle_rad = rng.chance(0.1) ? 2.0 * kPi : rng.uniform(kPi / 6.0, 2.0 * kPi);
      p.window_sigmas = shape == Shape::fov_steep ? 4.0 : window_sigmas(p.sigma_x_m);
      if (shape == Shape::fov_steep) p.sigma_x_m = p.sigma_y_m = rng.uniform(1.0, 3.0);
      break;
    case Shape::polynomial:
      p.kind = AdfKind::polynomial;
      p.radius_m = rng.uniform(0.3, std::min(8.0, limit));
      break;
  }
  assert_status(dfcov::ctrl::validate(p), Status::ok);
  return p;
}

// A pose anywhere on the map or up to 3 m beyond its edges (windows clipped by the map edge).
Pose random_pose(Rng& rng, const GridSpec& grid) {
  const Box b = grid.bounds();
  return Pose{rng.uniform(b.min_x_m - 3.0, b.max_x_m + 3.0), rng.uniform(b.min_y_m - 3.0, b.max_y_m + 3.0),
              rng.uniform(-4.0 * kPi, 4.0 * kPi)};
}

// The whole map, or a random block of it (possibly one cell, possibly away from the ADF).
CellWindow random_region(Rng& rng, const GridSpec& grid) {
  if (rng.chance(0.4)) return grid.whole();
  CellWindow r;
  r.col_begin = rng.integer(0, grid.cols - 1);
  r.col_end = rng.integer(r.col_begin + 1, grid.cols);
  r.row_begin = rng.integer(0, grid.rows - 1);
  r.row_end = rng.integer(r.row_begin + 1, grid.rows);
  return r;
}

CellWindow intersect(const CellWindow& a, const CellWindow& b) {
  CellWindow w{std::max(a.col_begin, b.col_begin), std::min(a.col_end, b.col_end), std::max(a.row_begin, b.row_begin),
               std::min(a.row_end, b.row_end)};
  return w.empty() ? CellWindow{} : w;
}

bool same_window(const CellWindow& a, const CellWindow& b) {
  if (a.empty() || b.empty()) return a.empty() && b.empty();
  return a.same_cells(b);
}

double safe_logistic(double u) {
  if (u >= 0.0) return 1.0 / (1.0 + std::exp(-u));
  const double e = std::exp(u);
  return e / (1.0 + e);
}

// The allowed error of a value against adf_value (see the header comment).
double value_tolerance(const AdfParams& p, const Pose& pose, const Vec2& q, double expected) {
  double tol = kRelTol * std::fabs(expected) + kAbsFloor * p.amplitude;
  if (p.kind == AdfKind::polynomial) {
    const double rho2 = p.radius_m * p.radius_m;
    const double gap = (q - pose.position()).squaredNorm() - rho2;
    tol += 8.0 * kEps * p.amplitude * std::fabs(gap) / rho2;
  }
  return tol;
}

struct Stats {
  double max_rel = 0.0;  // largest |raster − adf_value|/|adf_value| over values above 1e-280·A
  double max_factor_rel = 0.0;
  std::size_t cells = 0;
  std::size_t empty = 0;
  std::size_t clipped = 0;  // rasters with fewer cells than their window has on an unbounded map
};

void note_relative(double& slot, double got, double expected, double floor) {
  if (std::fabs(expected) > floor) slot = std::max(slot, std::fabs(got - expected) / std::fabs(expected));
}

// One placement: cells, values, factors and dx/dy tables against the per-cell evaluation.
void check_raster(const AdfParams& p, const Pose& pose, const GridSpec& grid, const CellWindow& region, Stats& stats) {
  const PreparedAdf prepared = dfcov::ctrl::prepare_adf(p, pose);
  const AdfRaster raster(prepared, grid, region);
  assert_true(raster.fits());
  const CellWindow window = grid.window_of(dfcov::ctrl::adf_window(p, pose));
  const CellWindow expected_cells = intersect(window, region);
  if (!same_window(raster.cells(), expected_cells)) {
    print_error("cells [%d, %d) × [%d, %d), expected [%d, %d) × [%d, %d)\n", raster.cells().col_begin,
                raster.cells().col_end, raster.cells().row_begin, raster.cells().row_end, expected_cells.col_begin,
                expected_cells.col_end, expected_cells.row_begin, expected_cells.row_end);
    fail();
  }
  assert_int_equal(raster.empty(), expected_cells.empty());
  if (raster.empty()) {
    ++stats.empty;
    return;
  }
  // The window's cells on a map with no edge (to count how many placements the edges clip).
  const double half = dfcov::ctrl::adf_window(p, pose).max_x_m - pose.x_m;
  if (static_cast<double>(expected_cells.col_end - expected_cells.col_begin) < 2.0 * half / grid.cell_m - 1.0 ||
      static_cast<double>(expected_cells.row_end - expected_cells.row_begin) < 2.0 * half / grid.cell_m - 1.0) {
    ++stats.clipped;
  }
  const std::int32_t n = raster.width();
  assert_int_equal(n, expected_cells.col_end - expected_cells.col_begin);
  constexpr double kSentinel = -12345.0;
  std::array<double, kMaxWindowSideCells + 1> out{};
  std::array<double, kMaxWindowSideCells + 1> out2{};
  std::array<double, kMaxWindowSideCells + 1> f1{};
  std::array<double, kMaxWindowSideCells + 1> f2{};
  const bool fov = p.kind == AdfKind::field_of_view;
  const bool poly = p.kind == AdfKind::polynomial;
  const double c = std::cos(pose.theta_rad);
  const double s = std::sin(pose.theta_rad);
  const double ch = std::cos(0.5 * p.fov_angle_rad);
  const double sh = std::sin(0.5 * p.fov_angle_rad);
  const double k = p.fov_slope_per_m;
  for (std::int32_t i = 0; i < n; ++i) {
    assert_true(raster.dx(i) == grid.cell_centre(expected_cells.col_begin + i, 0).x() - pose.x_m);
    assert_true(raster.dx_table()[i] == raster.dx(i));
  }
  for (std::int32_t row = expected_cells.row_begin; row < expected_cells.row_end; ++row) {
    assert_true(raster.dy(row) == grid.cell_centre(0, row).y() - pose.y_m);
    out.fill(kSentinel);
    out2.fill(kSentinel);
    f1.fill(kSentinel);
    f2.fill(kSentinel);
    raster.values(row, out.data());
    raster.values_and_factors(row, out2.data(), RowFactors{f1.data(), f2.data()});
    // Nothing written beyond the row (Gaussians write no factors at all).
    assert_true(out[static_cast<std::size_t>(n)] == kSentinel);
    assert_true(out2[static_cast<std::size_t>(n)] == kSentinel);
    assert_true(f1[static_cast<std::size_t>(n)] == kSentinel);
    assert_true(f2[static_cast<std::size_t>(n)] == kSentinel);
    for (std::int32_t i = 0; i < n; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const std::int32_t col = expected_cells.col_begin + i;
      const Vec2 q = grid.cell_centre(col, row);
      const double expected = dfcov::ctrl::adf_value(p, pose, q);
      const double tol = value_tolerance(p, pose, q, expected);
      if (!(std::fabs(out[u] - expected) <= tol)) {
        print_error("%s A %.17g σ (%.17g, %.17g) w %.17g k %.17g φ %.17g ρ %.17g at (%.17g, %.17g, %.17g), "
                    "cell (%d, %d)\n",
                    p.kind == AdfKind::gaussian ? "gaussian" : fov ? "fov" : "polynomial", p.amplitude, p.sigma_x_m,
                    p.sigma_y_m, p.window_sigmas, k, p.fov_angle_rad, p.radius_m, pose.x_m, pose.y_m, pose.theta_rad,
                    col, row);
        assert_close(out[u], expected, tol, 0.0);
      }
      note_relative(stats.max_rel, out[u], expected, 1e-280 * p.amplitude);
      assert_close(out2[u], out[u], 0.0, 4.0 * kEps);
      ++stats.cells;
      const double dx = q.x() - pose.x_m;
      const double dy = q.y() - pose.y_m;
      if (fov) {
        const double r1 = dx * s - dy * c;
        const double r2 = dx * c + dy * s;
        const double u1 = k * (r1 * ch + r2 * sh);
        const double u2 = k * (-r1 * ch + r2 * sh);
        const double e1 = safe_logistic(-u1);  // 1 − s1
        const double e2 = safe_logistic(-u2);
        assert_close(f1[u], e1, 1e-300, kRelTol);
        assert_close(f2[u], e2, 1e-300, kRelTol);
        note_relative(stats.max_factor_rel, f1[u], e1, 1e-280);
        note_relative(stats.max_factor_rel, f2[u], e2, 1e-280);
      } else if (poly) {
        const double rho2 = p.radius_m * p.radius_m;
        const double dist2 = dx * dx + dy * dy;
        const double factor = dist2 < rho2 ? -4.0 * p.amplitude * (dist2 - rho2) / (rho2 * rho2) : 0.0;
        assert_close(f1[u], factor, 8.0 * kEps * 4.0 * p.amplitude / rho2, kRelTol);
        // And it is the factor of the pose gradient: ∂d/∂(x, y) = f1·(q − p) (adf_sample).
        const dfcov::ctrl::AdfSample sample = dfcov::ctrl::adf_sample(p, pose, q);
        assert_close(f1[u] * dx, sample.gradient.x(), 1e-13 * p.amplitude, 1e-11);
        assert_close(f1[u] * dy, sample.gradient.y(), 1e-13 * p.amplitude, 1e-11);
      } else {
        assert_true(f1[u] == kSentinel);  // Gaussians use no factors
        assert_true(f2[u] == kSentinel);
      }
    }
  }
}

void raster_matches_adf_value(void** /*state*/) {
  Rng rng(77);
  for (Shape shape : kShapes) {
    Stats stats;
    const int placements = shape == Shape::fov_steep ? 200 : 400;
    for (int trial = 0; trial < placements; ++trial) {
      const GridSpec grid = grid_number(trial);
      const AdfParams p = random_params(rng, shape, grid);
      check_raster(p, random_pose(rng, grid), grid, random_region(rng, grid), stats);
    }
    print_message("%-26s %d placements, %zu cells (%zu empty, %zu clipped by the map or the region): max rel. error %.3g, "
                  "factors %.3g\n",
                  shape_name(shape), placements, stats.cells, stats.empty, stats.clipped, stats.max_rel,
                  stats.max_factor_rel);
    assert_true(stats.cells > 10000u);
    assert_true(stats.clipped > 10u);
  }
}

// Special placements: axis-aligned anisotropic Gaussians (b = 0: the separable branch with
// σx ≠ σy), θ = ±π/2 (cos θ rounds to 6e-17: b ≈ 0 but not 0), a pose exactly on a cell centre
// and on a cell corner, the largest window that fits, and a map smaller than the window.
void raster_special_placements(void** /*state*/) {
  Stats stats;
  const GridSpec grid{-3.0, -2.0, 0.5, 60, 56};
  AdfParams p;
  p.amplitude = 2.0;
  p.sigma_x_m = 3.0;
  p.sigma_y_m = 0.6;
  for (double theta : {0.0, kPi, 0.5 * kPi, -0.5 * kPi, 0.25 * kPi, 1e-12, -1e-9}) {
    for (const Vec2& at : {Vec2(10.25, 9.25), Vec2(10.0, 9.0), Vec2(-3.0, -2.0), Vec2(26.99, 25.99)}) {
      check_raster(p, Pose{at.x(), at.y(), theta}, grid, grid.whole(), stats);
      AdfParams fov = p;
      fov.kind = AdfKind::field_of_view;
      fov.sigma_y_m = fov.sigma_x_m;
      for (double phi : {kPi / 6.0, kPi, 2.0 * kPi}) {
        fov.fov_angle_rad = phi;
        check_raster(fov, Pose{at.x(), at.y(), theta}, grid, grid.whole(), stats);
      }
    }
  }
  // The widest window that fits: 127 cells of 0.5 m (σ·w = 31.5 m); the recurrence walks up to
  // 126 cells from a clamped peak.
  const GridSpec big{0.0, 0.0, 0.5, 200, 200};
  Rng rng(5);
  double worst_big = 0.0;
  for (int trial = 0; trial < 60; ++trial) {
    AdfParams wide;
    wide.amplitude = 1.0;
    wide.window_sigmas = 10.0;
    wide.sigma_x_m = 3.15;
    wide.sigma_y_m = 3.15 / rng.uniform(1.0, 5.0);
    if (trial % 2) std::swap(wide.sigma_x_m, wide.sigma_y_m);
    Stats s;
    check_raster(wide, Pose{rng.uniform(40.0, 60.0), rng.uniform(40.0, 60.0), rng.angle()}, big, big.whole(), s);
    worst_big = std::max(worst_big, s.max_rel);
  }
  print_message("windows of 127 cells: max rel. error %.3g\n", worst_big);
  // A map smaller than the window (10 m × 8 m against ±12 m): every cell is in it.
  const GridSpec tiny{5.0, 5.0, 0.5, 20, 16};
  AdfParams iso;
  iso.sigma_x_m = iso.sigma_y_m = 3.0;
  check_raster(iso, Pose{9.0, 8.0, 0.4}, tiny, tiny.whole(), stats);
  check_raster(p, Pose{9.0, 8.0, 0.4}, tiny, tiny.whole(), stats);
  assert_int_equal(AdfRaster(dfcov::ctrl::prepare_adf(iso, Pose{9.0, 8.0, 0.4}), tiny, tiny.whole()).cells().cell_count(),
                   tiny.cell_count());
  // A region away from the ADF: empty.
  const AdfRaster away(dfcov::ctrl::prepare_adf(iso, Pose{0.0, 0.0, 0.0}), grid, CellWindow{50, 60, 50, 56});
  assert_true(away.empty());
  assert_true(away.fits());
  print_message("special placements: %zu cells, max rel. error %.3g\n", stats.cells, stats.max_rel);
}

// The steepest borders: the separable form of e^(−u) would overflow, so every cell is evaluated
// directly, with the numerically safe logistic. Values and factors still match, including
// cells deep in the shadow (u ≈ −2000: value 0) and on the border.
void steep_field_of_view_takes_the_direct_path(void** /*state*/) {
  Rng rng(200);
  Stats stats;
  for (int trial = 0; trial < 300; ++trial) {
    const GridSpec grid = grid_number(trial);
    AdfParams p = random_params(rng, Shape::fov_steep, grid);
    p.fov_slope_per_m = trial % 3 == 0 ? 200.0 : rng.uniform(100.0, 1000.0);
    check_raster(p, random_pose(rng, grid), grid, rng.chance(0.5) ? grid.whole() : random_region(rng, grid), stats);
  }
  print_message("steep field of view: %zu cells, max rel. error %.3g, factors %.3g\n", stats.cells, stats.max_rel,
                stats.max_factor_rel);
  assert_true(stats.cells > 10000u);
}

// add_adf adds gain·d over the raster's cells of a buffer laid over a block, and nothing
// elsewhere; accumulate_adf (whole map) equals Σ adf_value over each window.
void add_adf_equals_accumulated_adf_value(void** /*state*/) {
  Rng rng(31);
  std::size_t total_touched = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const GridSpec grid = grid_number(trial);
    const CellWindow block = random_region(rng, grid);
    const CellWindow region = rng.chance(0.5) ? block : intersect(block, random_region(rng, grid));
    if (region.empty()) continue;
    const std::size_t cells = block.cell_count();
    for (std::size_t i = 0; i < cells; ++i) {
      g_map[i] = g_expected[i] = rng.uniform(-1.0, 1.0);
      g_tolerance[i] = 0.0;
    }
    const CellBuffer buffer{g_map.data(), block};
    const int adfs = rng.integer(1, 4);
    for (int a = 0; a < adfs; ++a) {
      const Shape shape = kShapes[rng.integer(0, 5)];
      const AdfParams p = random_params(rng, shape, grid);
      const Pose pose = random_pose(rng, grid);
      const double gain = rng.uniform(-2.0, 2.0);
      const AdfRaster raster(dfcov::ctrl::prepare_adf(p, pose), grid, region);
      assert_true(dfcov::ctrl::add_adf(raster, gain, buffer));
      const CellWindow w = intersect(grid.window_of(dfcov::ctrl::adf_window(p, pose)), region);
      for (std::int32_t row = w.row_begin; row < w.row_end; ++row) {
        for (std::int32_t col = w.col_begin; col < w.col_end; ++col) {
          const auto at = static_cast<std::size_t>((row - block.row_begin) * buffer.stride() + (col - block.col_begin));
          const Vec2 q = grid.cell_centre(col, row);
          const double value = dfcov::ctrl::adf_value(p, pose, q);
          const double term = gain * value;
          g_expected[at] += term;
          // This term's own tolerance, and a rounding of the sum.
          g_tolerance[at] += std::fabs(gain) * value_tolerance(p, pose, q, value) +
                             4.0 * kEps * (std::fabs(g_expected[at]) + std::fabs(term));
        }
      }
    }
    // Cells outside every window are untouched bit for bit.
    std::size_t touched = 0;
    for (std::size_t i = 0; i < cells; ++i) {
      if (g_tolerance[i] == 0.0) {
        assert_true(g_map[i] == g_expected[i]);
      } else {
        ++touched;
        assert_close(g_map[i], g_expected[i], g_tolerance[i], 0.0);
      }
    }
    total_touched += touched;
  }
  assert_true(total_touched > 20000u);
  // Bit-exact untouched cells: one ADF, zero prefill, cells outside its window stay 0.0.
  const GridSpec grid = grid_number(0);
  AdfParams p;
  p.sigma_x_m = p.sigma_y_m = 1.0;
  const Pose pose{10.0, 10.0, 0.3};
  std::fill(g_map.begin(), g_map.begin() + static_cast<std::ptrdiff_t>(grid.cell_count()), 0.0);
  assert_true(dfcov::ctrl::add_adf(AdfRaster(dfcov::ctrl::prepare_adf(p, pose), grid, grid.whole()), 1.5,
                                   CellBuffer{g_map.data(), grid.whole()}));
  const CellWindow w = grid.window_of(dfcov::ctrl::adf_window(p, pose));
  for (std::int32_t row = 0; row < grid.rows; ++row) {
    for (std::int32_t col = 0; col < grid.cols; ++col) {
      const bool inside = col >= w.col_begin && col < w.col_end && row >= w.row_begin && row < w.row_end;
      const double v = g_map[grid.index(col, row)];
      if (!inside) {
        assert_true(v == 0.0);
      } else {
        const double e = 1.5 * dfcov::ctrl::adf_value(p, pose, grid.cell_centre(col, row));
        assert_close(v, e, 1.5 * kAbsFloor, kRelTol);
      }
    }
  }
}

void accumulate_adf_equals_adf_value(void** /*state*/) {
  Rng rng(41);
  for (int trial = 0; trial < 60; ++trial) {
    const GridSpec grid = grid_number(trial);
    const std::size_t cells = grid.cell_count();
    std::fill(g_map.begin(), g_map.begin() + static_cast<std::ptrdiff_t>(cells), 0.0);
    std::fill(g_expected.begin(), g_expected.begin() + static_cast<std::ptrdiff_t>(cells), 0.0);
    double amplitude_sum = 0.0;
    for (int a = 0; a < 5; ++a) {
      const PlacedAdf adf{random_params(rng, kShapes[rng.integer(0, 5)], grid), random_pose(rng, grid)};
      dfcov::ctrl::accumulate_adf(grid, adf, Span<double>(g_map.data(), cells));
      amplitude_sum += adf.params.amplitude;
      const CellWindow w = grid.window_of(dfcov::ctrl::adf_window(adf.params, adf.pose));
      for (std::int32_t row = w.row_begin; row < w.row_end; ++row) {
        for (std::int32_t col = w.col_begin; col < w.col_end; ++col) {
          g_expected[grid.index(col, row)] += dfcov::ctrl::adf_value(adf.params, adf.pose, grid.cell_centre(col, row));
        }
      }
    }
    for (std::size_t i = 0; i < cells; ++i) {
      assert_close(g_map[i], g_expected[i], kAbsFloor * amplitude_sum + 8.0 * kEps * amplitude_sum, kRelTol);
    }
  }
}

// A window wider than the row kernel holds (σ·w = 50 m: 200 cells of 0.5 m): the raster does
// not fit, add_adf adds nothing and says so, and accumulate_adf evaluates cell by cell.
void too_wide_window_falls_back_to_adf_value(void** /*state*/) {
  const GridSpec grid{0.0, 0.0, 0.5, 200, 200};
  const std::size_t cells = grid.cell_count();
  for (AdfKind kind : {AdfKind::gaussian, AdfKind::field_of_view, AdfKind::polynomial}) {
    AdfParams p;
    p.kind = kind;
    p.amplitude = 1.3;
    p.sigma_x_m = 5.0;
    p.sigma_y_m = kind == AdfKind::gaussian ? 2.0 : 5.0;
    p.window_sigmas = 10.0;
    p.radius_m = 50.0;
    const Pose pose{50.0, 45.0, 0.7};
    const AdfRaster raster(dfcov::ctrl::prepare_adf(p, pose), grid, grid.whole());
    assert_false(raster.fits());
    assert_true(raster.empty());
    std::fill(g_map.begin(), g_map.begin() + static_cast<std::ptrdiff_t>(cells), 0.25);
    assert_false(dfcov::ctrl::add_adf(raster, 1.0, CellBuffer{g_map.data(), grid.whole()}));
    for (std::size_t i = 0; i < cells; ++i) assert_true(g_map[i] == 0.25);
    std::fill(g_map.begin(), g_map.begin() + static_cast<std::ptrdiff_t>(cells), 0.0);
    dfcov::ctrl::accumulate_adf(grid, PlacedAdf{p, pose}, Span<double>(g_map.data(), cells));
    const CellWindow w = grid.window_of(dfcov::ctrl::adf_window(p, pose));
    assert_true(w.col_end - w.col_begin > kMaxWindowSideCells);
    for (std::int32_t row = 0; row < grid.rows; ++row) {
      for (std::int32_t col = 0; col < grid.cols; ++col) {
        const bool inside = col >= w.col_begin && col < w.col_end && row >= w.row_begin && row < w.row_end;
        const double e = inside ? dfcov::ctrl::adf_value(p, pose, grid.cell_centre(col, row)) : 0.0;
        assert_true(g_map[grid.index(col, row)] == e);
      }
    }
    // A region narrower than the kernel's limit makes the same ADF fit again.
    const CellWindow region{20, 100, 30, 90};
    Stats stats;
    check_raster(p, pose, grid, region, stats);
    assert_true(stats.cells == region.cell_count());
  }
}

// ----- adf_period_bound -----

// The window-truncated ADF at every cell of `cells` (0 outside the ADF's own window).
void truncated(const GridSpec& grid, const AdfParams& p, const Pose& pose, const CellWindow& cells, double* out) {
  const CellWindow w = grid.window_of(dfcov::ctrl::adf_window(p, pose));
  const std::int32_t stride = cells.col_end - cells.col_begin;
  for (std::int32_t row = cells.row_begin; row < cells.row_end; ++row) {
    for (std::int32_t col = cells.col_begin; col < cells.col_end; ++col) {
      const bool inside = col >= w.col_begin && col < w.col_end && row >= w.row_begin && row < w.row_end;
      out[(row - cells.row_begin) * stride + (col - cells.col_begin)] =
          inside ? dfcov::ctrl::adf_value(p, pose, grid.cell_centre(col, row)) : 0.0;
    }
  }
}

struct MoveStats {
  int moves = 0;
  int edge_moves = 0;     // moves that changed the set of cells in the window
  double max_ratio = 0.0;  // max over moves of max_c |δ(c)|/b
  double max_edge_ratio = 0.0;
};

// Every cell of the map, for the move now → next: max |d(next) − d(now)| ≤ b.
void check_move(const GridSpec& grid, const AdfParams& p, const Pose& now, const Pose& next, double reach_m,
                double turn_rad, MoveStats& stats) {
  const double b = dfcov::ctrl::adf_period_bound(p, reach_m, turn_rad);
  assert_true(std::isfinite(b) && b >= 0.0);
  const CellWindow w_now = grid.window_of(dfcov::ctrl::adf_window(p, now));
  const CellWindow w_next = grid.window_of(dfcov::ctrl::adf_window(p, next));
  // Only cells of the two windows can be non-zero.
  CellWindow cells{std::min(w_now.col_begin, w_next.col_begin), std::max(w_now.col_end, w_next.col_end),
                   std::min(w_now.row_begin, w_next.row_begin), std::max(w_now.row_end, w_next.row_end)};
  if (w_now.empty()) cells = w_next;
  if (w_next.empty()) cells = w_now;
  ++stats.moves;
  if (cells.empty()) return;
  const bool edge = !same_window(w_now, w_next);
  if (edge) ++stats.edge_moves;
  truncated(grid, p, now, cells, g_map.data());
  truncated(grid, p, next, cells, g_expected.data());
  double worst = 0.0;
  std::size_t worst_cell = 0;
  for (std::size_t i = 0; i < cells.cell_count(); ++i) {
    const double change = std::fabs(g_expected[i] - g_map[i]);
    if (change > worst) {
      worst = change;
      worst_cell = i;
    }
  }
  if (!(worst <= b * (1.0 + 1e-12) + 1e-14 * p.amplitude)) {
    print_error("kind %d A %.17g σ (%.17g, %.17g) w %.17g k %.17g φ %.17g ρ %.17g, (%.17g, %.17g, %.17g) → "
                "(%.17g, %.17g, %.17g), reach %.17g turn %.17g: |δ| %.17g at cell %zu > b %.17g\n",
                static_cast<int>(p.kind), p.amplitude, p.sigma_x_m, p.sigma_y_m, p.window_sigmas, p.fov_slope_per_m,
                p.fov_angle_rad, p.radius_m, now.x_m, now.y_m, now.theta_rad, next.x_m, next.y_m, next.theta_rad,
                reach_m, turn_rad, worst, worst_cell, b);
    fail();
  }
  if (b > 0.0) {
    stats.max_ratio = std::max(stats.max_ratio, worst / b);
    if (edge) stats.max_edge_ratio = std::max(stats.max_edge_ratio, worst / b);
  }
}

Pose random_move(Rng& rng, const Pose& now, double reach_m, double turn_rad) {
  const double dir = rng.angle();
  const double dist = rng.chance(0.5) ? reach_m : reach_m * std::sqrt(rng.unit());  // full speed or any
  const double turn = rng.chance(0.5) ? (rng.chance(0.5) ? turn_rad : -turn_rad) : rng.uniform(-turn_rad, turn_rad);
  return Pose{now.x_m + dist * std::cos(dir), now.y_m + dist * std::sin(dir), now.theta_rad + turn};
}

void period_bound_bounds_every_cell(void** /*state*/) {
  Rng rng(909);
  for (Shape shape : kShapes) {
    if (shape == Shape::fov_near_limit) continue;  // the brief's range of k is covered by Shape::fov
    MoveStats stats;
    for (int trial = 0; trial < 150; ++trial) {
      const GridSpec grid = grid_number(trial % 2);  // 0.5 m and 1 m cells
      const AdfParams p = random_params(rng, shape, grid);
      const Pose now = random_pose(rng, grid);
      const double reach = std::pow(10.0, rng.uniform(-2.0, 0.5));  // 1 cm … 3.2 m
      const double turn = rng.chance(0.1) ? 0.0 : rng.chance(0.1) ? kPi : rng.uniform(0.0, 1.5);
      for (int move = 0; move < 12; ++move) check_move(grid, p, now, random_move(rng, now, reach, turn), reach, turn, stats);
    }
    print_message("%-26s %d moves (%d change the window): max |δ|/b %.6f (window-edge moves %.6f)\n",
                  shape_name(shape), stats.moves, stats.edge_moves, stats.max_ratio, stats.max_edge_ratio);
    assert_true(stats.edge_moves > stats.moves / 4);
  }
}

// Moves that carry a row or column of cell centres across the window edge: the pose is put so
// that a line of centres lies just inside (or just outside) the window's edge, then moved at
// full reach straight out of (into) it, with a full turn. The jump there is the truncated
// ADF's value at the edge, which adf_edge_value bounds.
void period_bound_holds_across_the_window_edge(void** /*state*/) {
  Rng rng(4242);
  MoveStats stats;
  for (int trial = 0; trial < 600; ++trial) {
    const GridSpec grid = grid_number(trial % 2);
    const Shape shape = trial % 4 == 0 ? Shape::isotropic
                        : trial % 4 == 1 ? Shape::anisotropic
                        : trial % 4 == 2 ? Shape::fov
                                         : Shape::polynomial;
    AdfParams p = random_params(rng, shape, grid);
    if (p.kind != AdfKind::polynomial) p.window_sigmas = rng.uniform(1.0, 2.5);  // edges where d is large
    const double half = dfcov::ctrl::adf_window(p, Pose{}).max_x_m;
    const double reach = rng.uniform(0.01, 1.5);
    const double turn = rng.uniform(0.0, 1.0);
    // A column of centres at x_c; the window's left edge at x_c − tiny (just inside) or x_c + tiny.
    const std::int32_t col = rng.integer(10, grid.cols - 10);
    const double x_c = grid.cell_centre(col, 0).x();
    const double tiny = rng.chance(0.5) ? 1e-9 : rng.uniform(0.0, 0.1 * grid.cell_m);
    const bool inside = rng.chance(0.5);
    Pose now{x_c + half + (inside ? -tiny : tiny), rng.uniform(grid.bounds().min_y_m, grid.bounds().max_y_m),
             rng.angle()};
    // Inside: move right (the column leaves the window); outside: move left (it enters).
    const double dx = (inside ? 1.0 : -1.0) * reach;
    const double angle = rng.uniform(-0.3, 0.3);
    const double turn_now = rng.chance(0.5) ? turn : -turn;
    Pose next{now.x_m + dx * std::cos(angle), now.y_m + std::fabs(dx) * std::sin(angle), now.theta_rad + turn_now};
    if (rng.chance(0.5)) {  // the same along y with rows
      std::swap(now.x_m, now.y_m);
      std::swap(next.x_m, next.y_m);
      now.y_m += grid.origin_y_m - grid.origin_x_m;
      next.y_m += grid.origin_y_m - grid.origin_x_m;
    }
    check_move(grid, p, now, next, reach, turn, stats);
  }
  print_message("window-edge moves: %d (%d change the window), max |δ|/b %.6f\n", stats.moves, stats.edge_moves,
                stats.max_edge_ratio);
  assert_true(stats.edge_moves > stats.moves / 2);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(raster_matches_adf_value),
      cmocka_unit_test(raster_special_placements),
      cmocka_unit_test(steep_field_of_view_takes_the_direct_path),
      cmocka_unit_test(add_adf_equals_accumulated_adf_value),
      cmocka_unit_test(accumulate_adf_equals_adf_value),
      cmocka_unit_test(too_wide_window_falls_back_to_adf_value),
      cmocka_unit_test(period_bound_bounds_every_cell),
      cmocka_unit_test(period_bound_holds_across_the_window_edge),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
