// Coverage tiles (docs/framework.md §8): the 16-bit quantisation of a tile and the max-merge of
// tiles between agents' estimates.
//
//  * quantise_down: the decoded value count·step (computed exactly as merge_tile decodes it)
//    never exceeds the value, and falls short of it by less than one step below the clamp; the
//    count is the largest that does not exceed it ((count + 1)·step > value below the clamp).
//    "Less than one step" is checked as value − decoded < step + 4·ε·value: the exact floor
//    leaves a gap < step, but the decoded product count·step and the subtraction each round
//    by ≤ ½ ulp(value), so a correct quantiser can show a gap of step + 1 ulp(value) (seen:
//    1.09e-12·step at 65530 steps; 4·ε·value ≤ 5.8e-11·step). Non-positive and NaN values give
//    0; anything ≥ 65535·step·(1 + 1e-12) (incl. +∞, 1e300) clamps to 65535.
//  * make_tile → merge_tile round trip: merged ≤ original exactly (no tolerance); merged >
//    original − step − 4·ε·original below the clamp, merged = 65535·step above it.
//  * a partial edge tile has zero counts outside the map, and merging one (even with every
//    count set) writes exactly the in-map cells of the tile: every other cell of the map and
//    every cell of the storage beyond the map (read through value()) stays exactly 0.
//  * max-merge is idempotent and commutative (bit for bit), and an estimate built from parts
//    of the samples and from exchanged tiles never exceeds the true attained coverage,
//    integrated exactly per cell from every agent's ADF (accumulate_adf × duration, or the
//    exact decayed weight (1.13) for persistent tasks): value ≤ truth·(1 + 1e-12), the
//    relative slack covering only the different summation order of the two sums.
//
// Estimates are ≈ 1 MB each, so they live in static storage.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/estimate/coverage_estimate.hpp"
#include "dfcov/controller/estimate/coverage_tile.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::GridSpec;
using dfcov::Pose;
using dfcov::Span;
using dfcov::Status;
using dfcov::ctrl::AdfKind;
using dfcov::ctrl::AdfParams;
using dfcov::ctrl::CoverageEstimate;
using dfcov::ctrl::CoverageSample;
using dfcov::ctrl::CoverageTile;
using dfcov::ctrl::kMaxMapCells;
using dfcov::ctrl::kTileCells;
using dfcov::ctrl::kTileMaxCount;
using dfcov::ctrl::kTileSideCells;
using dfcov::ctrl::PlacedAdf;
using dfcov::ctrl::quantise_down;
using dfcov::ctrl::SampleOutcome;
using dfcov::ctrl::tile_step_for;
using dfcov::test::Rng;

constexpr double kStepSlack = 1e-12;   // relative, on where the clamp starts
constexpr double kTruthSlack = 1e-12;  // relative, on "never above the truth"

CoverageEstimate g_a;
CoverageEstimate g_b;
CoverageEstimate g_c;
CoverageEstimate g_d;

// The value of a count as merge_tile decodes it.
double decoded(std::uint16_t count, double step) { return count * step; }

// ---------------------------------------------------------------------------------------------
// quantise_down

void check_quantised(double value, double step) {
  const std::uint16_t q = quantise_down(value, step);
  const double back = decoded(q, step);
  if (!(value > 0.0)) {  // 0, negatives, NaN
    if (q != 0) {
      print_error("quantise_down(%.17g, %.17g) = %u, expected 0\n", value, step, unsigned{q});
      fail();
    }
    return;
  }
  if (back > value) {
    print_error("quantise_down(%.17g, %.17g) = %u decodes to %.17g > value (by %.3g)\n", value, step,
                unsigned{q}, back, back - value);
    fail();
  }
  // At the clamp itself, value/step may round either way: 65534 there is still short by less
  // than one step (checked below); clearly above it, only the clamp will do.
  const double top = decoded(kTileMaxCount, step);
  if (value >= top * (1.0 + kStepSlack)) {
    if (q != kTileMaxCount) {
      print_error("quantise_down(%.17g, %.17g) = %u, expected the clamp 65535 (value ≥ %.17g)\n", value,
                  step, unsigned{q}, top);
      fail();
    }
    return;
  }
  if (!(value - back < step + 4.0 * std::numeric_limits<double>::epsilon() * value)) {
    print_error("quantise_down(%.17g, %.17g) = %u decodes to %.17g: short by %.17g ≥ one step\n", value,
                step, unsigned{q}, back, value - back);
    fail();
  }
  // And it is the largest such count: one more would decode above the value.
  if (q < kTileMaxCount && !(decoded(static_cast<std::uint16_t>(q + 1), step) > value)) {
    print_error("quantise_down(%.17g, %.17g) = %u, but %u decodes to %.17g ≤ value\n", value, step, unsigned{q},
                unsigned{q} + 1u, decoded(static_cast<std::uint16_t>(q + 1), step));
    fail();
  }
}

void quantise_down_special_values(void** /*state*/) {
  const double step = tile_step_for(3.0);
  assert_int_equal(quantise_down(0.0, step), 0);
  assert_int_equal(quantise_down(-0.0, step), 0);
  assert_int_equal(quantise_down(-1.0, step), 0);
  assert_int_equal(quantise_down(-1e300, step), 0);
  assert_int_equal(quantise_down(-std::numeric_limits<double>::infinity(), step), 0);
  assert_int_equal(quantise_down(std::numeric_limits<double>::quiet_NaN(), step), 0);
  assert_int_equal(quantise_down(std::numeric_limits<double>::denorm_min(), step), 0);
  assert_int_equal(quantise_down(1e300, step), kTileMaxCount);
  assert_int_equal(quantise_down(std::numeric_limits<double>::max(), step), kTileMaxCount);
  assert_int_equal(quantise_down(std::numeric_limits<double>::infinity(), step), kTileMaxCount);
  assert_int_equal(quantise_down(6.0, step), kTileMaxCount);   // exactly 2·C*
  assert_int_equal(quantise_down(60.0, step), kTileMaxCount);  // far above 2·C*
  // A bad step encodes nothing.
  assert_int_equal(quantise_down(1.0, 0.0), 0);
  assert_int_equal(quantise_down(1.0, -1.0), 0);
  assert_int_equal(quantise_down(1.0, std::numeric_limits<double>::quiet_NaN()), 0);
  // Exact multiples decode to themselves.
  assert_int_equal(quantise_down(decoded(1234, step), step), 1234);
  assert_int_equal(quantise_down(1.0, 0.25), 4);
  assert_int_equal(quantise_down(0.9999999, 0.25), 3);
}

void quantise_down_never_above_and_short_by_less_than_a_step(void** /*state*/) {
  Rng rng(0x7115e001u);
  for (int trial = 0; trial < 400; ++trial) {
    // Steps from the task rule for random C*, and arbitrary steps.
    const double step = trial % 2 == 0 ? tile_step_for(std::exp(rng.uniform(std::log(1e-3), std::log(1e4))))
                                       : std::exp(rng.uniform(std::log(1e-9), std::log(1e3)));
    const double top = decoded(kTileMaxCount, step);
    for (int i = 0; i < 200; ++i) check_quantised(rng.uniform(0.0, 1.2 * top), step);
    for (int i = 0; i < 20; ++i) check_quantised(rng.uniform(0.0, 3.0 * step), step);
    for (int i = 0; i < 10; ++i) check_quantised(-rng.uniform(0.0, top), step);
    // Near integer multiples of the step, including the clamp and the counts around it: the
    // decoded product and value/step round independently here.
    for (int i = 0; i < 200; ++i) {
      int k = rng.integer(0, kTileMaxCount + 1);
      if (i < 8) k = kTileMaxCount - 4 + i;  // 65531 … 65538
      const double exact = k * step;
      double v = exact;
      for (int u = 0; u < 4; ++u) {
        check_quantised(v, step);
        v = std::nextafter(v, 0.0);
      }
      v = exact;
      for (int u = 0; u < 4; ++u) {
        v = std::nextafter(v, std::numeric_limits<double>::infinity());
        check_quantised(v, step);
      }
      check_quantised(exact * (1.0 - 1e-15), step);
      check_quantised(exact * (1.0 + 1e-15), step);
      check_quantised(static_cast<double>(k) / (1.0 / step), step);  // a differently rounded k·step
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Scenes: random agents, their samples, and the truth.

AdfParams random_params(Rng& rng, double amplitude_scale) {
  AdfParams p;
  const int kind = rng.integer(0, 2);
  p.amplitude = amplitude_scale * rng.uniform(0.5, 1.5);
  if (kind == 0) {
    p.kind = AdfKind::gaussian;
    p.sigma_x_m = rng.uniform(0.6, 2.0);
    p.sigma_y_m = rng.uniform(0.6, 2.0);
  } else if (kind == 1) {
    p.kind = AdfKind::field_of_view;
    p.sigma_x_m = rng.uniform(1.0, 2.5);
    p.fov_slope_per_m = rng.uniform(1.0, 4.0);
    p.fov_angle_rad = rng.uniform(0.8, 2.5);
  } else {
    p.kind = AdfKind::polynomial;
    p.radius_m = rng.uniform(1.0, 4.0);
  }
  return p;
}

struct Sample {
  CoverageSample s;
  double next_time_s;  // when the agent moved to its next pose (or the end of the scene)
};

// `agents` agents each sampling with its own period (= its hold time) and moving by a random
// walk; samples sorted by time. The agent truly stays at each sampled pose until its next one.
std::vector<Sample> make_scene(Rng& rng, const GridSpec& grid, int agents, double end_s,
                               double amplitude_scale) {
  std::vector<Sample> out;
  for (int a = 0; a < agents; ++a) {
    const AdfParams params = random_params(rng, amplitude_scale);
    const double period = rng.uniform(0.08, 0.3);
    Pose pose{rng.uniform(grid.origin_x_m, grid.origin_x_m + grid.width_m()),
              rng.uniform(grid.origin_y_m, grid.origin_y_m + grid.height_m()), rng.angle()};
    const double offset = rng.uniform(0.0, period);
    for (int k = 0;; ++k) {
      const double t = offset + k * period;
      if (t > end_s) break;
      Sample smp{};
      smp.s.source_id = static_cast<std::uint16_t>(10 + a);
      smp.s.time_s = t;
      smp.s.hold_s = period;
      smp.s.adf = PlacedAdf{params, pose};
      smp.next_time_s = std::min(offset + (k + 1) * period, end_s);
      out.push_back(smp);
      pose.x_m = std::clamp(pose.x_m + rng.uniform(-0.4, 0.4), grid.origin_x_m, grid.origin_x_m + grid.width_m());
      pose.y_m = std::clamp(pose.y_m + rng.uniform(-0.4, 0.4), grid.origin_y_m, grid.origin_y_m + grid.height_m());
      pose.theta_rad += rng.uniform(-0.3, 0.3);
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Sample& x, const Sample& y) { return x.s.time_s < y.s.time_s; });
  return out;
}

// The true attained coverage at time t: every pose held until the next one, integrated
// exactly per cell; persistent tasks weight an interval [a, b] by ∫_a^b e^{δ(t−τ)} dτ.
std::vector<double> truth_at(const GridSpec& grid, const std::vector<Sample>& scene, double decay, double t) {
  std::vector<double> truth(grid.cell_count(), 0.0);
  std::vector<double> d(grid.cell_count(), 0.0);
  for (const Sample& smp : scene) {
    const double a = smp.s.time_s;
    const double b = std::min(smp.next_time_s, t);
    if (!(b > a)) continue;
    const double w = decay == 0.0 ? b - a : (std::exp(decay * (t - b)) - std::exp(decay * (t - a))) / -decay;
    std::fill(d.begin(), d.end(), 0.0);
    accumulate_adf(grid, smp.s.adf, Span<double>(d.data(), d.size()));
    for (std::size_t i = 0; i < d.size(); ++i) truth[i] += w * d[i];
  }
  return truth;
}

std::vector<double> values_of(const CoverageEstimate& e) {
  std::vector<double> v(e.grid().cell_count());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = e.value(i);
  return v;
}

void assert_same_values(const CoverageEstimate& x, const CoverageEstimate& y, const char* what) {
  assert_int_equal(x.grid().cell_count(), y.grid().cell_count());
  for (std::size_t i = 0; i < x.grid().cell_count(); ++i) {
    if (x.value(i) != y.value(i)) {  // bit for bit (no NaN can be there)
      print_error("%s: cell %zu differs: %.17g vs %.17g\n", what, i, x.value(i), y.value(i));
      fail();
    }
  }
}

void assert_not_above_truth(const CoverageEstimate& e, const std::vector<double>& truth, const char* what) {
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (!(e.value(i) <= truth[i] * (1.0 + kTruthSlack))) {
      print_error("%s: cell %zu: estimate %.17g > truth %.17g (relative excess %.3g)\n", what, i, e.value(i),
                  truth[i], (e.value(i) - truth[i]) / truth[i]);
      fail();
    }
  }
}

void exchange_all_tiles(const CoverageEstimate& from, CoverageEstimate& to, std::uint16_t id) {
  static CoverageTile tile;
  for (std::int32_t r = 0; r < from.tile_rows(); ++r) {
    for (std::int32_t c = 0; c < from.tile_cols(); ++c) {
      assert_status(from.make_tile(id, c, r, tile), Status::ok);
      assert_status(to.merge_tile(tile), Status::ok);
    }
  }
}

GridSpec odd_grid() {
  GridSpec g;
  g.origin_x_m = -3.0;
  g.origin_y_m = 1.5;
  g.cell_m = 0.5;
  g.cols = 37;  // 3 tiles, the last 5 cells wide
  g.rows = 21;  // 2 tiles, the last 5 cells high
  return g;
}

// Delivers the scene's samples (those `keep` accepts) with times in (from_s, until_s] in time
// order, advancing to each, then advances to until_s.
template <typename Keep>
void deliver(CoverageEstimate& e, const std::vector<Sample>& scene, double from_s, double until_s, Keep&& keep) {
  for (const Sample& smp : scene) {
    if (smp.s.time_s > until_s) break;
    if (smp.s.time_s <= from_s || !keep(smp)) continue;
    assert_status(e.advance_to(std::max(e.time_s(), smp.s.time_s)), Status::ok);
    const SampleOutcome o = e.add_sample(smp.s);
    assert_true(o == SampleOutcome::integrated || o == SampleOutcome::first);
  }
  assert_status(e.advance_to(until_s), Status::ok);
}

// ---------------------------------------------------------------------------------------------
// Round trip and edge tiles

void round_trip_is_below_and_within_a_step(void** /*state*/) {
  Rng rng(0x7115e002u);
  const GridSpec grid = odd_grid();
  const double required = 2.0;
  const double step = tile_step_for(required);
  const double top = decoded(kTileMaxCount, step);
  int below_clamp = 0;
  int clamped = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const std::vector<Sample> scene = make_scene(rng, grid, 5, 4.0, 1.5);
    assert_status(g_a.configure(grid, trial % 2 == 0 ? 0.0 : -0.1, required), Status::ok);
    assert_status(g_b.configure(grid, trial % 2 == 0 ? 0.0 : -0.1, required), Status::ok);
    deliver(g_a, scene, -1.0, 4.0, [](const Sample&) { return true; });
    assert_status(g_b.advance_to(4.0), Status::ok);
    exchange_all_tiles(g_a, g_b, 1);
    for (std::size_t i = 0; i < grid.cell_count(); ++i) {
      const double orig = g_a.value(i);
      const double got = g_b.value(i);
      if (!(got <= orig)) {
        print_error("cell %zu: merged %.17g > original %.17g\n", i, got, orig);
        fail();
      }
      if (orig < top) {
        ++below_clamp;
        if (!(orig - got < step + 4.0 * std::numeric_limits<double>::epsilon() * orig)) {
          print_error("cell %zu: merged %.17g short of original %.17g by ≥ one step %.3g\n", i, got, orig, step);
          fail();
        }
      } else {
        ++clamped;
        assert_true(got == top);
      }
    }
  }
  assert_true(below_clamp > 1000);
  assert_true(clamped > 10);  // the scenes do reach above 2·C*
}

void partial_edge_tile_stays_inside_the_map(void** /*state*/) {
  Rng rng(0x7115e003u);
  const GridSpec grid = odd_grid();
  const double required = 1.0;
  assert_status(g_a.configure(grid, 0.0, required), Status::ok);
  // Cover everything, including the edge cells, so the in-map part of edge tiles is non-zero.
  const std::vector<Sample> scene = make_scene(rng, grid, 8, 3.0, 1.0);
  deliver(g_a, scene, -1.0, 3.0, [](const Sample&) { return true; });
  assert_int_equal(g_a.tile_cols(), 3);
  assert_int_equal(g_a.tile_rows(), 2);

  static CoverageTile tile;
  for (std::int32_t tr = 0; tr < g_a.tile_rows(); ++tr) {
    for (std::int32_t tc = 0; tc < g_a.tile_cols(); ++tc) {
      assert_status(g_a.make_tile(7, tc, tr, tile), Status::ok);
      assert_int_equal(tile.source_id, 7);
      assert_int_equal(tile.tile_col, tc);
      assert_int_equal(tile.tile_row, tr);
      assert_true(tile.time_s == 3.0);
      assert_true(tile.coverage_per_count == tile_step_for(required));
      for (std::int32_t r = 0; r < kTileSideCells; ++r) {
        for (std::int32_t c = 0; c < kTileSideCells; ++c) {
          const std::int32_t col = tc * kTileSideCells + c;
          const std::int32_t row = tr * kTileSideCells + r;
          const std::uint16_t count = tile.counts[static_cast<std::size_t>(r * kTileSideCells + c)];
          if (col >= grid.cols || row >= grid.rows) {
            assert_int_equal(count, 0);
          } else {
            assert_int_equal(count, quantise_down(g_a.value(grid.index(col, row)), tile.coverage_per_count));
          }
        }
      }
    }
  }
  assert_status(g_a.make_tile(7, 3, 0, tile), Status::out_of_range);
  assert_status(g_a.make_tile(7, 0, 2, tile), Status::out_of_range);
  assert_status(g_a.make_tile(7, -1, 0, tile), Status::out_of_range);
  assert_status(g_a.make_tile(7, 0, -1, tile), Status::out_of_range);

  // A forged edge tile with every count set, outside the map too: only the in-map cells of
  // the tile may change; every other cell of the map and of the storage stays exactly 0.
  for (std::int32_t tr = 0; tr < 2; ++tr) {
    for (std::int32_t tc = 0; tc < 3; ++tc) {
      assert_status(g_b.configure(grid, 0.0, required), Status::ok);
      tile = CoverageTile{};
      tile.source_id = 9;
      tile.time_s = 0.0;
      tile.tile_col = tc;
      tile.tile_row = tr;
      tile.coverage_per_count = 0.001;
      tile.counts.fill(kTileMaxCount);
      assert_status(g_b.merge_tile(tile), Status::ok);
      const double full = decoded(kTileMaxCount, 0.001);
      for (std::int32_t row = 0; row < grid.rows; ++row) {
        for (std::int32_t col = 0; col < grid.cols; ++col) {
          const bool in_tile = col / kTileSideCells == tc && row / kTileSideCells == tr;
          const double v = g_b.value(grid.index(col, row));
          if (v != (in_tile ? full : 0.0)) {
            print_error("tile (%d, %d): cell (%d, %d) = %.17g, expected %.17g\n", tc, tr, col, row, v,
                        in_tile ? full : 0.0);
            fail();
          }
        }
      }
      for (std::size_t i = grid.cell_count(); i < kMaxMapCells; ++i) {
        if (g_b.value(i) != 0.0) {
          print_error("tile (%d, %d): storage cell %zu beyond the map = %.17g\n", tc, tr, i, g_b.value(i));
          fail();
        }
      }
    }
  }
  // Tiles that cannot be merged change nothing and say why.
  assert_status(g_b.configure(grid, 0.0, required), Status::ok);
  tile.tile_col = 3;
  tile.tile_row = 0;
  assert_status(g_b.merge_tile(tile), Status::out_of_range);
  tile.tile_col = 0;
  tile.tile_row = -1;
  assert_status(g_b.merge_tile(tile), Status::out_of_range);
  tile.tile_row = 0;
  tile.coverage_per_count = 0.0;
  assert_status(g_b.merge_tile(tile), Status::invalid_argument);
  tile.coverage_per_count = std::numeric_limits<double>::quiet_NaN();
  assert_status(g_b.merge_tile(tile), Status::not_finite);
  tile.coverage_per_count = 0.001;
  tile.time_s = 1.0;  // after the estimate's time (0)
  assert_status(g_b.merge_tile(tile), Status::invalid_argument);
  tile.time_s = std::numeric_limits<double>::quiet_NaN();
  assert_status(g_b.merge_tile(tile), Status::not_finite);
  for (std::size_t i = 0; i < kMaxMapCells; ++i) assert_true(g_b.value(i) == 0.0);
}

// ---------------------------------------------------------------------------------------------
// Max-merge

void merge_is_idempotent_and_commutative(void** /*state*/) {
  Rng rng(0x7115e004u);
  const GridSpec grid = odd_grid();
  for (int trial = 0; trial < 4; ++trial) {
    const double decay = trial % 2 == 0 ? 0.0 : -0.15;
    const std::vector<Sample> scene = make_scene(rng, grid, 6, 5.0, 1.0);
    // Three agents that each saw a different, overlapping part of the samples, with tiles
    // made at different times.
    auto part = [](int who) {
      return [who](const Sample& s) { return (s.s.source_id + who) % 3 != 0; };
    };
    static CoverageTile tiles_a[6];
    static CoverageTile tiles_b[6];
    assert_status(g_a.configure(grid, decay, 2.0), Status::ok);
    deliver(g_a, scene, -1.0, 3.0, part(0));
    assert_status(g_b.configure(grid, decay, 2.0), Status::ok);
    deliver(g_b, scene, -1.0, 4.0, part(1));
    for (std::int32_t k = 0; k < 6; ++k) {
      assert_status(g_a.make_tile(1, k % 3, k / 3, tiles_a[k]), Status::ok);
      assert_status(g_b.make_tile(2, k % 3, k / 3, tiles_b[k]), Status::ok);
    }
    // C and D: the same own samples; C merges A's tiles then B's, D B's then A's.
    assert_status(g_c.configure(grid, decay, 2.0), Status::ok);
    deliver(g_c, scene, -1.0, 5.0, part(2));
    assert_status(g_d.configure(grid, decay, 2.0), Status::ok);
    deliver(g_d, scene, -1.0, 5.0, part(2));
    assert_same_values(g_c, g_d, "same samples");
    const std::vector<double> before = values_of(g_c);
    for (const CoverageTile& t : tiles_a) assert_status(g_c.merge_tile(t), Status::ok);
    for (const CoverageTile& t : tiles_b) assert_status(g_c.merge_tile(t), Status::ok);
    for (const CoverageTile& t : tiles_b) assert_status(g_d.merge_tile(t), Status::ok);
    for (const CoverageTile& t : tiles_a) assert_status(g_d.merge_tile(t), Status::ok);
    assert_same_values(g_c, g_d, "A then B vs B then A");
    // Interleaved order too.
    assert_status(g_d.configure(grid, decay, 2.0), Status::ok);
    deliver(g_d, scene, -1.0, 5.0, part(2));
    for (int k = 5; k >= 0; --k) {
      assert_status(g_d.merge_tile(tiles_b[k]), Status::ok);
      assert_status(g_d.merge_tile(tiles_a[k]), Status::ok);
    }
    assert_same_values(g_c, g_d, "interleaved");
    // The merges did something (the test is not vacuous).
    int raised = 0;
    for (std::size_t i = 0; i < before.size(); ++i) raised += g_c.value(i) > before[i] ? 1 : 0;
    assert_true(raised > 20);
    // Idempotent: merging everything again, in any order, changes nothing.
    const std::vector<double> once = values_of(g_c);
    for (int rep = 0; rep < 2; ++rep) {
      for (const CoverageTile& t : tiles_b) assert_status(g_c.merge_tile(t), Status::ok);
      for (const CoverageTile& t : tiles_a) assert_status(g_c.merge_tile(t), Status::ok);
    }
    for (std::size_t i = 0; i < once.size(); ++i) {
      if (g_c.value(i) != once[i]) {
        print_error("merging twice changed cell %zu: %.17g → %.17g\n", i, once[i], g_c.value(i));
        fail();
      }
    }
  }
}

void exchanged_estimates_never_exceed_the_truth(void** /*state*/) {
  Rng rng(0x7115e005u);
  const GridSpec grid = odd_grid();
  for (int trial = 0; trial < 6; ++trial) {
    const double decay = trial % 3 == 0 ? 0.0 : (trial % 3 == 1 ? -0.05 : -0.4);
    const double end_s = 6.0;
    const std::vector<Sample> scene = make_scene(rng, grid, 5, end_s, 1.0);
    // A hears agents 10–13, B hears 11–14; each loses a random 25 % of what it hears.
    std::vector<bool> a_gets(scene.size());
    std::vector<bool> b_gets(scene.size());
    for (std::size_t i = 0; i < scene.size(); ++i) {
      a_gets[i] = scene[i].s.source_id != 14 && !rng.chance(0.25);
      b_gets[i] = scene[i].s.source_id != 10 && !rng.chance(0.25);
    }
    auto keep_of = [&scene](const std::vector<bool>& gets) {
      return [&scene, &gets](const Sample& s) { return gets[static_cast<std::size_t>(&s - scene.data())]; };
    };
    assert_status(g_a.configure(grid, decay, 3.0), Status::ok);
    assert_status(g_b.configure(grid, decay, 3.0), Status::ok);
    double exchanged_gain = 0.0;
    // Exchange every 1.5 s: A → B then B → A (B's tiles then carry part of A's own).
    for (int step = 1; step <= 4; ++step) {
      const double t = 1.5 * step;
      deliver(g_a, scene, t - 1.5, t, keep_of(a_gets));
      deliver(g_b, scene, t - 1.5, t, keep_of(b_gets));
      const std::vector<double> a_before = values_of(g_a);
      exchange_all_tiles(g_a, g_b, 1);
      exchange_all_tiles(g_b, g_a, 2);
      for (std::size_t i = 0; i < a_before.size(); ++i) exchanged_gain += g_a.value(i) - a_before[i];
      const std::vector<double> truth = truth_at(grid, scene, decay, t);
      assert_not_above_truth(g_a, truth, "A after exchange");
      assert_not_above_truth(g_b, truth, "B after exchange");
    }
    assert_true(exchanged_gain > 0.0);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(quantise_down_special_values),
      cmocka_unit_test(quantise_down_never_above_and_short_by_less_than_a_step),
      cmocka_unit_test(round_trip_is_below_and_within_a_step),
      cmocka_unit_test(partial_edge_tile_stays_inside_the_map),
      cmocka_unit_test(merge_is_idempotent_and_commutative),
      cmocka_unit_test(exchanged_estimates_never_exceed_the_truth),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
