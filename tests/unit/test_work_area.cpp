// The work area of a tick (work_area.hpp) against straightforward evaluation, cell by cell and
// bit for bit:
//  - bound_segments() over whole rows of the block and over random stretches of them tiles the
//    stretch in column order, and each segment's bound and count equal the per-cell sums Σ_j b_j
//    and Σ_j 1 over every covering neighbour whose window grown by its reach (and one cell)
//    holds the cell, summed in neighbour order from 0; row_segments() (built once per tick, a
//    band of rows at a time) equals bound_segments() over the whole row;
//  - others() equals Σ_j d_j from AdfRaster::values(), and AdfRaster::add_row (the fused form
//    add_adf uses) equals values() times the gain, for every ADF kind;
//  - after coverage_term, own_now() holds the own ADF's values in its window and 0 on the rest
//    of the block (prepare clears only that ring).
// Random teams of up to kMaxNeighbours neighbours, clustered or spread, clipped by the map edge,
// on 0.5 m and 1 m cells, with reaches from 5 cm to 1.5 m and turns up to 1.2 rad a period.
#include <algorithm>
#include <array>
#include <cmath>

#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/adf/adf_raster.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/decide/coverage_term.hpp"
#include "dfcov/controller/decide/work_area.hpp"
#include "dfcov/controller/task/cost.hpp"
#include "dfcov/controller/task/task_field.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers
#include "random_adf.hpp"

namespace {

using dfcov::Box;
using dfcov::CellWindow;
using dfcov::GridSpec;
using dfcov::kPi;
using dfcov::Pose;
using dfcov::Span;
using dfcov::Status;
using dfcov::ctrl::AdfKind;
using dfcov::ctrl::AdfParams;
using dfcov::ctrl::AdfRaster;
using dfcov::ctrl::BoundSegment;
using dfcov::ctrl::CoveringNeighbour;
using dfcov::ctrl::kMaxNeighbours;
using dfcov::ctrl::kMaxWindowSideCells;
using dfcov::ctrl::PlacedAdf;
using dfcov::ctrl::TaskField;
using dfcov::ctrl::TaskKind;
using dfcov::ctrl::TaskSpec;
using dfcov::ctrl::WorkArea;
using dfcov::test::Rng;
using dfcov::test::random_adf;

WorkArea g_work;
TaskField g_task;

CellWindow clipped(const CellWindow& a, const CellWindow& b) {
  const CellWindow w{std::max(a.col_begin, b.col_begin), std::min(a.col_end, b.col_end),
                     std::max(a.row_begin, b.row_begin), std::min(a.row_end, b.row_end)};
  return w.empty() ? CellWindow{} : w;
}

bool holds(const CellWindow& w, std::int32_t col, std::int32_t row) {
  return !w.empty() && col >= w.col_begin && col < w.col_end && row >= w.row_begin && row < w.row_end;
}

struct Trial {
  GridSpec grid{};
  PlacedAdf own{};
  double own_reach_m = 0.0;
  std::array<CoveringNeighbour, kMaxNeighbours> neighbours{};
  std::size_t count = 0;
};

Trial draw_trial(Rng& rng, int index) {
  Trial t;
  t.grid = index % 2 == 0 ? GridSpec{-2.0, 1.0, 0.5, 60, 60} : GridSpec{-2.0, 1.0, 1.0, 30, 30};
  const Box b = t.grid.bounds();
  const double spread = rng.chance(0.6) ? rng.uniform(1.0, 6.0) : 30.0;
  const double cx = rng.uniform(b.min_x_m, b.max_x_m);
  const double cy = rng.uniform(b.min_y_m, b.max_y_m);
  auto near = [&](double c, double lo, double hi) { return std::clamp(c + rng.uniform(-spread, spread), lo, hi); };
  do {
    t.own.params = random_adf(rng);
    t.own.params.sigma_x_m = std::min(t.own.params.sigma_x_m, 2.5);  // the block must fit
    t.own.params.sigma_y_m = std::min(t.own.params.sigma_y_m, 2.5);
    t.own.pose = Pose{near(cx, b.min_x_m, b.max_x_m), near(cy, b.min_y_m, b.max_y_m), rng.angle()};
    t.own_reach_m = rng.uniform(0.05, 1.0);
  } while (!WorkArea::fits(t.grid, t.own.params, t.own_reach_m));
  // Every few trials, the full capacity.
  t.count = index % 5 == 0 ? kMaxNeighbours : static_cast<std::size_t>(rng.integer(0, 12));
  for (std::size_t j = 0; j < t.count; ++j) {
    CoveringNeighbour& n = t.neighbours[j];
    n.adf.params = random_adf(rng);
    n.adf.pose = Pose{near(cx, b.min_x_m - 3.0, b.max_x_m + 3.0), near(cy, b.min_y_m - 3.0, b.max_y_m + 3.0), rng.angle()};
    n.reach_m = std::pow(10.0, rng.uniform(-1.3, std::log10(1.5)));
    n.turn_rad = rng.chance(0.2) ? 0.0 : rng.uniform(0.05, 1.2);
  }
  return t;
}

void prepare(const Trial& t, bool weighted, std::array<float, dfcov::ctrl::kMaxMapCells>& weights) {
  assert_status(g_task.configure(t.grid), Status::ok);
  TaskSpec spec;
  spec.kind = TaskKind::static_density;
  assert_status(g_task.set_task(spec), Status::ok);
  for (std::size_t k = 0; k < t.grid.cell_count(); ++k) weights[k] = static_cast<float>(0.5 + 0.001 * static_cast<double>(k % 997));
  const Span<const float> w = weighted ? Span<const float>(weights.data(), t.grid.cell_count()) : Span<const float>();
  assert_status(g_work.prepare(g_task, w, t.own, t.own_reach_m,
                               Span<const CoveringNeighbour>(t.neighbours.data(), t.count)),
                Status::ok);
  assert_true(g_work.unit_weights() == !weighted);
}

std::array<float, dfcov::ctrl::kMaxMapCells> g_weights;

void bound_segments_are_the_per_cell_sums(void** /*state*/) {
  Rng rng(20261224);
  int cells_checked = 0;
  int cells_with_three_or_more = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Trial t = draw_trial(rng, trial);
    prepare(t, trial % 3 == 0, g_weights);
    const CellWindow& block = g_work.block();
    std::array<CellWindow, kMaxNeighbours> reach{};
    std::array<double, kMaxNeighbours> b{};
    for (std::size_t j = 0; j < t.count; ++j) {
      const CoveringNeighbour& n = t.neighbours[j];
      const Box w = dfcov::ctrl::adf_window(n.adf.params, n.adf.pose);
      const double by = n.reach_m + t.grid.cell_m;
      reach[j] = clipped(t.grid.window_of(Box{w.min_x_m - by, w.min_y_m - by, w.max_x_m + by, w.max_y_m + by}), block);
      b[j] = dfcov::ctrl::adf_period_bound(n.adf.params, n.reach_m, n.turn_rad);
    }
    std::array<BoundSegment, dfcov::ctrl::kMaxBoundSegments> segments{};
    for (std::int32_t row = block.row_begin; row < block.row_end; ++row) {
      // The whole row, then a random stretch of it.
      const std::int32_t a = block.col_begin + static_cast<std::int32_t>(rng.uniform(0.0, 0.5) * (block.col_end - block.col_begin));
      const std::int32_t e = block.col_end - static_cast<std::int32_t>(rng.uniform(0.0, 0.5) * (block.col_end - a));
      for (int stretch = 0; stretch < 2; ++stretch) {
        const std::int32_t col_begin = stretch == 0 ? block.col_begin : a;
        const std::int32_t col_end = stretch == 0 ? block.col_end : e;
        const std::size_t n = g_work.bound_segments(row, col_begin, col_end, segments.data());
        assert_true(n >= 1 && n <= segments.size());
        std::int32_t col = col_begin;
        for (std::size_t k = 0; k < n; ++k) {
          const BoundSegment& seg = segments[k];
          if (seg.col_begin != col || seg.col_end <= seg.col_begin) {
            print_error("trial %d row %d: segment %zu is [%d, %d), expected to start at %d\n", trial, row, k,
                        seg.col_begin, seg.col_end, col);
            fail();
          }
          for (; col < seg.col_end; ++col) {
            double sum = 0.0;
            double many = 0.0;
            for (std::size_t j = 0; j < t.count; ++j) {
              if (!holds(reach[j], col, row)) continue;
              sum += b[j];
              many += 1.0;
            }
            if (seg.bound != sum || seg.count != many) {
              print_error("trial %d cell (%d, %d): bound %.17g count %g, per cell %.17g and %g\n", trial, col, row,
                          seg.bound, seg.count, sum, many);
              fail();
            }
            ++cells_checked;
            if (many >= 3.0) ++cells_with_three_or_more;
          }
        }
        assert_int_equal(col, col_end);
        if (stretch == 1) continue;
        // What the descent pass reads: the same segments, from the bands built once per tick.
        const Span<const BoundSegment> cached = g_work.row_segments(row);
        assert_int_equal(cached.size(), n);
        for (std::size_t k = 0; k < n; ++k) {
          assert_true(cached[k].col_begin == segments[k].col_begin && cached[k].col_end == segments[k].col_end &&
                      cached[k].bound == segments[k].bound && cached[k].count == segments[k].count);
        }
      }
    }
  }
  print_message("%d cells checked, %d of them in reach of three neighbours or more\n", cells_checked,
                cells_with_three_or_more);
  assert_true(cells_with_three_or_more > cells_checked / 10);  // the overlaps are exercised
}

void others_and_own_now_are_the_rasters(void** /*state*/) {
  Rng rng(7);
  std::array<double, kMaxWindowSideCells> row{};
  for (int trial = 0; trial < 200; ++trial) {
    const Trial t = draw_trial(rng, trial);
    prepare(t, trial % 2 == 1, g_weights);
    const CellWindow& block = g_work.block();
    // Σ_j d_j, straightforwardly, over the block; d_j from values(), the plain row evaluator.
    static std::array<double, dfcov::ctrl::kMaxWorkCells> expected;
    std::fill(expected.begin(), expected.begin() + static_cast<std::ptrdiff_t>(block.cell_count()), 0.0);
    for (std::size_t j = 0; j < t.count; ++j) {
      const AdfRaster raster(dfcov::ctrl::prepare_adf(t.neighbours[j].adf.params, t.neighbours[j].adf.pose), t.grid,
                             block);
      assert_true(raster.fits());
      for (std::int32_t r = raster.cells().row_begin; r < raster.cells().row_end; ++r) {
        raster.values(r, row.data());
        for (std::int32_t i = 0; i < raster.width(); ++i) {
          expected[g_work.offset(raster.cells().col_begin + i, r)] += 1.0 * row[static_cast<std::size_t>(i)];
        }
      }
    }
    for (std::size_t k = 0; k < block.cell_count(); ++k) {
      if (g_work.others()[k] != expected[k]) {
        print_error("trial %d cell %zu: others %.17g, Σ values %.17g\n", trial, k, g_work.others()[k], expected[k]);
        fail();
      }
    }
    // Leave garbage where prepare does not clear, to see that coverage_term overwrites it.
    const dfcov::ctrl::PreparedAdf own = dfcov::ctrl::prepare_adf(t.own.params, t.own.pose);
    const AdfRaster own_raster(own, t.grid, block);
    for (std::int32_t r = own_raster.cells().row_begin; r < own_raster.cells().row_end; ++r) {
      for (std::int32_t i = 0; i < own_raster.width(); ++i) g_work.own_now()[g_work.offset(own_raster.cells().col_begin + i, r)] = -1.0;
    }
    (void)dfcov::ctrl::coverage_term(g_work, dfcov::ctrl::CostParams{}, own);
    for (std::int32_t r = block.row_begin; r < block.row_end; ++r) {
      const bool in_rows = r >= own_raster.cells().row_begin && r < own_raster.cells().row_end;
      if (in_rows) own_raster.values(r, row.data());
      for (std::int32_t c = block.col_begin; c < block.col_end; ++c) {
        const double want = holds(own_raster.cells(), c, r)
                                ? row[static_cast<std::size_t>(c - own_raster.cells().col_begin)]
                                : 0.0;
        const double got = g_work.own_now()[g_work.offset(c, r)];
        if (got != want) {
          print_error("trial %d cell (%d, %d): own_now %.17g, the raster %.17g\n", trial, c, r, got, want);
          fail();
        }
      }
    }
  }
}

void add_row_is_values_times_the_gain(void** /*state*/) {
  Rng rng(99);
  const GridSpec grid{-2.0, 1.0, 0.5, 60, 60};
  std::array<double, kMaxWindowSideCells> values{};
  std::array<double, kMaxWindowSideCells> sum{};
  std::array<int, 3> kinds{};  // Gaussian, field of view, polynomial
  for (int trial = 0; trial < 400; ++trial) {
    PlacedAdf adf{random_adf(rng), rng.pose(-5.0, 30.0)};
    const AdfRaster raster(dfcov::ctrl::prepare_adf(adf.params, adf.pose), grid, grid.window_of(grid.bounds()));
    if (!raster.fits() || raster.empty()) continue;
    ++kinds[adf.params.kind == AdfKind::gaussian ? 0 : adf.params.kind == AdfKind::field_of_view ? 1 : 2];
    const double gain = rng.uniform(-2.0, 2.0);
    for (std::int32_t r = raster.cells().row_begin; r < raster.cells().row_end; ++r) {
      raster.values(r, values.data());
      for (std::int32_t i = 0; i < raster.width(); ++i) sum[static_cast<std::size_t>(i)] = 0.25 * i;
      raster.add_row(r, gain, sum.data());
      for (std::int32_t i = 0; i < raster.width(); ++i) {
        const auto u = static_cast<std::size_t>(i);
        assert_true(sum[u] == 0.25 * i + gain * values[u]);
      }
    }
  }
  for (int k : kinds) assert_true(k > 20);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(bound_segments_are_the_per_cell_sums),
      cmocka_unit_test(others_and_own_now_are_the_rasters),
      cmocka_unit_test(add_row_is_values_times_the_gain),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
