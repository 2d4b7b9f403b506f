// The attained-coverage estimate Î (docs/framework.md §8) of one agent: pose samples under a
// zero-order hold, effective coverage (1.10) and persistent coverage (1.12)–(1.13).
//
// Tolerances (all relative to the expected value; cells outside every ADF window must be
// exactly 0 on both sides, since the estimate and accumulate_adf use the same windows):
//  * "changes nothing" (duplicate, late, rejected samples): bit for bit.
//  * out-of-order delivery: ≤ in-order delivery and ≤ the exact truth, with 1e-12 relative
//    slack for the different order of the floating-point sums (and decay products).
//  * effective coverage, stationary agent, N periods of T: d(q)·N·T to 1e-12 (a sum of N ≤ 200
//    equal terms rounds by ≤ N·ε ≈ 4e-14).
//  * persistent coverage vs the closed form (1.13) d(q)(1 − e^{δt})/(−δ) at t = kT: 1e-9 (k up
//    to 400 decay products and sums, each ≈ ε); pure decay e^{δΔt}: 1e-12 (one or ten products).
//  * a gap longer than hold_s credits d(q)·hold_s: 1e-12.
//  * a tile from the past merged into a later estimate: count·step·e^{δ·age} to 1e-12.
//  * a sample whose held pose comes with its values already evaluated (the agent's own pose,
//    from its last coverage pass): bit for bit the estimate that evaluates the ADF itself; the
//    values are really used (doubled values give another estimate), and they are ignored when
//    they belong to another pose (one ulp off) or cover a clipped part of the window.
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
using dfcov::CellWindow;
using dfcov::ctrl::AdfKind;
using dfcov::ctrl::AdfParams;
using dfcov::ctrl::AdfRaster;
using dfcov::ctrl::CellBuffer;
using dfcov::ctrl::EvaluatedAdf;
using dfcov::ctrl::CoverageEstimate;
using dfcov::ctrl::CoverageSample;
using dfcov::ctrl::CoverageTile;
using dfcov::ctrl::kMaxMapCells;
using dfcov::ctrl::kTileSideCells;
using dfcov::ctrl::PlacedAdf;
using dfcov::ctrl::SampleOutcome;
using dfcov::test::Rng;

constexpr double kSumSlack = 1e-12;

CoverageEstimate g_a;
CoverageEstimate g_b;
CoverageEstimate g_c;

GridSpec test_grid() {
  GridSpec g;
  g.origin_x_m = -5.0;
  g.origin_y_m = -4.0;
  g.cell_m = 0.4;
  g.cols = 40;
  g.rows = 30;
  return g;
}

AdfParams gaussian(double amplitude, double sx, double sy) {
  AdfParams p;
  p.kind = AdfKind::gaussian;
  p.amplitude = amplitude;
  p.sigma_x_m = sx;
  p.sigma_y_m = sy;
  return p;
}

AdfParams random_params(Rng& rng) {
  AdfParams p;
  const int kind = rng.integer(0, 2);
  p.amplitude = rng.uniform(0.5, 1.5);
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

CoverageSample sample(std::uint16_t id, double t, double hold, const AdfParams& params, const Pose& pose) {
  CoverageSample s;
  s.source_id = id;
  s.time_s = t;
  s.hold_s = hold;
  s.adf = PlacedAdf{params, pose};
  return s;
}

// d(q) at every cell, over the ADF's window (exactly what the estimate integrates).
std::vector<double> adf_on_grid(const GridSpec& grid, const PlacedAdf& adf) {
  std::vector<double> d(grid.cell_count(), 0.0);
  accumulate_adf(grid, adf, Span<double>(d.data(), d.size()));
  return d;
}

std::vector<double> values_of(const CoverageEstimate& e) {
  std::vector<double> v(e.grid().cell_count());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = e.value(i);
  return v;
}

void assert_unchanged(const CoverageEstimate& e, const std::vector<double>& before, const char* what) {
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (e.value(i) != before[i]) {
      print_error("%s changed cell %zu: %.17g → %.17g\n", what, i, before[i], e.value(i));
      fail();
    }
  }
}

void assert_same(const CoverageEstimate& x, const CoverageEstimate& y, const char* what) {
  for (std::size_t i = 0; i < x.grid().cell_count(); ++i) {
    if (x.value(i) != y.value(i)) {
      print_error("%s: cell %zu differs: %.17g vs %.17g\n", what, i, x.value(i), y.value(i));
      fail();
    }
  }
}

void assert_scaled(const CoverageEstimate& e, const std::vector<double>& d, double factor, double rel,
                   const char* what) {
  int nonzero = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double expected = d[i] * factor;
    nonzero += expected > 0.0 ? 1 : 0;
    if (!::dfcov::test::is_close(e.value(i), expected, 0.0, rel)) {
      print_error("%s: cell %zu = %.17g, expected %.17g (relative error %.3g > %.3g)\n", what, i, e.value(i),
                  expected, std::fabs(e.value(i) - expected) / expected, rel);
      fail();
    }
  }
  assert_true(nonzero > 20);
}

void assert_at_most(const CoverageEstimate& e, const std::vector<double>& bound, const char* what) {
  for (std::size_t i = 0; i < bound.size(); ++i) {
    if (!(e.value(i) <= bound[i] * (1.0 + kSumSlack))) {
      print_error("%s: cell %zu: %.17g > bound %.17g (relative excess %.3g)\n", what, i, e.value(i), bound[i],
                  (e.value(i) - bound[i]) / bound[i]);
      fail();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 6. Configuration and time

void configure_rejects_bad_parameters(void** /*state*/) {
  GridSpec grid = test_grid();
  assert_status(g_a.configure(grid, 0.1, 1.0), Status::invalid_argument);  // δ > 0
  assert_status(g_a.advance_to(1.0), Status::not_configured);
  assert_true(g_a.add_sample(sample(1, 0.0, 0.1, gaussian(1, 1, 1), Pose{})) == SampleOutcome::rejected);
  assert_status(g_a.configure(grid, 1e-300, 1.0), Status::invalid_argument);
  assert_status(g_a.configure(grid, 0.0, 0.0), Status::invalid_argument);   // C* = 0
  assert_status(g_a.configure(grid, 0.0, -1.0), Status::invalid_argument);  // C* < 0
  assert_status(g_a.configure(grid, std::numeric_limits<double>::quiet_NaN(), 1.0), Status::not_finite);
  assert_status(g_a.configure(grid, 0.0, std::numeric_limits<double>::quiet_NaN()), Status::not_finite);
  assert_status(g_a.configure(grid, -std::numeric_limits<double>::infinity(), 1.0), Status::not_finite);
  GridSpec big = grid;
  big.cols = static_cast<std::int32_t>(kMaxMapCells);
  big.rows = 2;
  assert_status(g_a.configure(big, 0.0, 1.0), Status::capacity_exceeded);
  big.cols = static_cast<std::int32_t>(kMaxMapCells) + 1;
  big.rows = 1;
  assert_status(g_a.configure(big, 0.0, 1.0), Status::capacity_exceeded);
  GridSpec bad = grid;
  bad.cell_m = 0.0;
  assert_status(g_a.configure(bad, 0.0, 1.0), Status::invalid_argument);
  bad = grid;
  bad.rows = 0;
  assert_status(g_a.configure(bad, 0.0, 1.0), Status::invalid_argument);
  // The full capacity itself is fine, and so is δ = 0 and δ < 0.
  big.cols = static_cast<std::int32_t>(kMaxMapCells);
  big.rows = 1;
  assert_status(g_a.configure(big, 0.0, 1.0), Status::ok);
  assert_status(g_a.configure(grid, -0.5, 1.0), Status::ok);
  assert_status(g_a.configure(grid, -0.0, 1.0), Status::ok);
}

void advance_to_refuses_going_back_and_nan(void** /*state*/) {
  const GridSpec grid = test_grid();
  assert_status(g_a.configure(grid, -0.2, 1.0), Status::ok);
  assert_true(g_a.time_s() == 0.0);
  assert_status(g_a.advance_to(2.0), Status::ok);
  const AdfParams p = gaussian(1.0, 1.0, 1.0);
  assert_true(g_a.add_sample(sample(1, 1.0, 0.5, p, Pose{0, 0, 0})) == SampleOutcome::first);
  assert_true(g_a.add_sample(sample(1, 1.5, 0.5, p, Pose{0, 0, 0})) == SampleOutcome::integrated);
  const std::vector<double> before = values_of(g_a);
  assert_status(g_a.advance_to(1.999), Status::invalid_argument);
  assert_status(g_a.advance_to(-1.0), Status::invalid_argument);
  assert_status(g_a.advance_to(std::numeric_limits<double>::quiet_NaN()), Status::not_finite);
  assert_status(g_a.advance_to(std::numeric_limits<double>::infinity()), Status::not_finite);
  assert_true(g_a.time_s() == 2.0);
  assert_unchanged(g_a, before, "a refused advance_to");
  assert_status(g_a.advance_to(2.0), Status::ok);  // standing still is fine
  assert_unchanged(g_a, before, "advance_to(now)");
  assert_status(g_a.advance_to(3.0), Status::ok);
  assert_true(g_a.time_s() == 3.0);
}

// ---------------------------------------------------------------------------------------------
// 3. Samples

void first_sample_credits_nothing(void** /*state*/) {
  const GridSpec grid = test_grid();
  assert_status(g_a.configure(grid, 0.0, 1.0), Status::ok);
  assert_status(g_a.advance_to(5.0), Status::ok);
  const AdfParams p = gaussian(2.0, 1.2, 0.8);
  assert_true(g_a.add_sample(sample(3, 1.0, 0.2, p, Pose{0.3, 0.1, 0.4})) == SampleOutcome::first);
  assert_true(g_a.add_sample(sample(4, 4.0, 0.2, p, Pose{-1.3, 0.1, 0.4})) == SampleOutcome::first);
  for (std::size_t i = 0; i < kMaxMapCells; ++i) assert_true(g_a.value(i) == 0.0);
  assert_true(g_a.add_sample(sample(3, 1.2, 0.2, p, Pose{0.3, 0.1, 0.4})) == SampleOutcome::integrated);
  assert_scaled(g_a, adf_on_grid(grid, PlacedAdf{p, Pose{0.3, 0.1, 0.4}}), 0.2, kSumSlack, "one interval");
}

void duplicated_and_late_samples_change_nothing(void** /*state*/) {
  Rng rng(0xe5717e01u);
  const GridSpec grid = test_grid();
  for (int trial = 0; trial < 4; ++trial) {
    const double decay = trial % 2 == 0 ? 0.0 : -0.3;
    const AdfParams p = random_params(rng);
    Pose poses[4];
    for (Pose& q : poses) q = rng.pose(-3.0, 3.0);
    // A: with duplicates and late samples; B: the clean sequence.
    assert_status(g_a.configure(grid, decay, 1.0), Status::ok);
    assert_status(g_b.configure(grid, decay, 1.0), Status::ok);
    for (CoverageEstimate* e : {&g_a, &g_b}) {
      assert_status(e->advance_to(0.2), Status::ok);
      assert_true(e->add_sample(sample(7, 0.0, 0.1, p, poses[0])) == SampleOutcome::first);
      assert_true(e->add_sample(sample(7, 0.1, 0.1, p, poses[1])) == SampleOutcome::integrated);
      assert_true(e->add_sample(sample(7, 0.2, 0.1, p, poses[2])) == SampleOutcome::integrated);
    }
    std::vector<double> before = values_of(g_a);
    // Duplicate of the last sample (same source, same time), even with a different pose.
    assert_true(g_a.add_sample(sample(7, 0.2, 0.1, p, poses[2])) == SampleOutcome::stale);
    assert_true(g_a.add_sample(sample(7, 0.2, 0.1, p, poses[3])) == SampleOutcome::stale);
    assert_unchanged(g_a, before, "a duplicated sample");
    // Older than the source's last: late.
    assert_true(g_a.add_sample(sample(7, 0.15, 0.1, p, poses[3])) == SampleOutcome::stale);
    assert_true(g_a.add_sample(sample(7, 0.1, 0.1, p, poses[1])) == SampleOutcome::stale);
    assert_true(g_a.add_sample(sample(7, 0.0, 0.1, p, poses[0])) == SampleOutcome::stale);
    assert_true(g_a.add_sample(sample(7, -5.0, 0.1, p, poses[0])) == SampleOutcome::stale);
    assert_unchanged(g_a, before, "a late sample");
    // And the source's track was not disturbed: the next samples credit exactly as in B.
    for (CoverageEstimate* e : {&g_a, &g_b}) {
      assert_status(e->advance_to(0.4), Status::ok);
      assert_true(e->add_sample(sample(7, 0.3, 0.1, p, poses[3])) == SampleOutcome::integrated);
      assert_true(e->add_sample(sample(7, 0.4, 0.1, p, poses[0])) == SampleOutcome::integrated);
    }
    assert_same(g_a, g_b, "after duplicates and late samples");
  }
}

void gap_longer_than_hold_credits_only_hold(void** /*state*/) {
  const GridSpec grid = test_grid();
  const AdfParams p = gaussian(1.3, 1.0, 1.5);
  const Pose pose{0.5, -0.7, 0.9};
  const std::vector<double> d = adf_on_grid(grid, PlacedAdf{p, pose});
  assert_status(g_a.configure(grid, 0.0, 1.0), Status::ok);
  assert_status(g_a.advance_to(10.0), Status::ok);
  assert_true(g_a.add_sample(sample(2, 1.0, 0.25, p, pose)) == SampleOutcome::first);
  assert_true(g_a.add_sample(sample(2, 9.0, 0.5, p, pose)) == SampleOutcome::integrated);  // 8 s gap
  assert_scaled(g_a, d, 0.25, kSumSlack, "a gap of 8 s with hold 0.25 s");
  // The hold is the previous sample's: the next gap of 1 s credits 0.5 s.
  assert_true(g_a.add_sample(sample(2, 10.0, 0.1, p, pose)) == SampleOutcome::integrated);
  assert_scaled(g_a, d, 0.75, kSumSlack, "then a gap of 1 s with hold 0.5 s");
  // Persistent: the held interval [1, 1.25] decays from its end to now (t = 10).
  const double delta = -0.2;
  assert_status(g_a.configure(grid, delta, 1.0), Status::ok);
  assert_status(g_a.advance_to(10.0), Status::ok);
  assert_true(g_a.add_sample(sample(2, 1.0, 0.25, p, pose)) == SampleOutcome::first);
  assert_true(g_a.add_sample(sample(2, 9.0, 0.5, p, pose)) == SampleOutcome::integrated);
  const double w = (std::exp(delta * (10.0 - 1.25)) - std::exp(delta * (10.0 - 1.0))) / -delta;
  assert_scaled(g_a, d, w, kSumSlack, "persistent: a gap with hold");
}

void invalid_samples_are_rejected_and_change_nothing(void** /*state*/) {
  const GridSpec grid = test_grid();
  const AdfParams p = gaussian(1.0, 1.0, 1.0);
  const Pose pose{0.0, 0.0, 0.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (CoverageEstimate* e : {&g_a, &g_b}) {
    assert_status(e->configure(grid, -0.1, 1.0), Status::ok);
    assert_status(e->advance_to(1.0), Status::ok);
    assert_true(e->add_sample(sample(1, 0.5, 0.1, p, pose)) == SampleOutcome::first);
    assert_true(e->add_sample(sample(1, 0.6, 0.1, p, Pose{1.0, 0.5, 0.2})) == SampleOutcome::integrated);
  }
  const std::vector<double> before = values_of(g_a);

  std::vector<CoverageSample> bad;
  bad.push_back(sample(1, 1.5, 0.1, p, pose));               // after the estimate's time
  bad.push_back(sample(1, nan, 0.1, p, pose));
  bad.push_back(sample(1, inf, 0.1, p, pose));
  bad.push_back(sample(1, 0.8, 0.0, p, pose));               // hold = 0
  bad.push_back(sample(1, 0.8, -0.1, p, pose));              // hold < 0
  bad.push_back(sample(1, 0.8, nan, p, pose));
  bad.push_back(sample(1, 0.8, inf, p, pose));
  bad.push_back(sample(1, 0.8, 0.1, p, Pose{nan, 0.0, 0.0}));  // NaN pose
  bad.push_back(sample(1, 0.8, 0.1, p, Pose{0.0, nan, 0.0}));
  bad.push_back(sample(1, 0.8, 0.1, p, Pose{0.0, 0.0, nan}));
  bad.push_back(sample(1, 0.8, 0.1, p, Pose{inf, 0.0, 0.0}));
  AdfParams q = p;
  q.sigma_x_m = 0.0;  // bad ADF parameters
  bad.push_back(sample(1, 0.8, 0.1, q, pose));
  q = p;
  q.amplitude = -1.0;
  bad.push_back(sample(1, 0.8, 0.1, q, pose));
  q = p;
  q.amplitude = nan;
  bad.push_back(sample(1, 0.8, 0.1, q, pose));
  q = p;
  q.kind = AdfKind::field_of_view;
  q.fov_angle_rad = 7.0;
  bad.push_back(sample(1, 0.8, 0.1, q, pose));
  q = p;
  q.kind = AdfKind::polynomial;
  q.radius_m = -1.0;
  bad.push_back(sample(1, 0.8, 0.1, q, pose));
  for (const CoverageSample& s : bad) {
    assert_true(g_a.add_sample(s) == SampleOutcome::rejected);
    CoverageSample other = s;  // a new source: not registered either
    other.source_id = 99;
    assert_true(g_a.add_sample(other) == SampleOutcome::rejected);
  }
  assert_unchanged(g_a, before, "rejected samples");
  // The tracks are untouched: source 1 continues exactly as in B, source 99 is still new.
  for (CoverageEstimate* e : {&g_a, &g_b}) {
    assert_true(e->add_sample(sample(1, 0.7, 0.1, p, pose)) == SampleOutcome::integrated);
    assert_true(e->add_sample(sample(99, 0.7, 0.1, p, pose)) == SampleOutcome::first);
    assert_true(e->add_sample(sample(99, 0.8, 0.1, p, pose)) == SampleOutcome::integrated);
  }
  assert_same(g_a, g_b, "after rejected samples");
}

// Out-of-order delivery of the same sample set never gives more than in-order delivery, nor
// more than the truth.
struct Scene {
  std::vector<CoverageSample> samples;  // in time order
  std::vector<double> next_time;        // when that agent truly left the sampled pose
};

Scene make_scene(Rng& rng, int agents, double end_s) {
  Scene sc;
  struct Tmp {
    CoverageSample s;
    double next;
  };
  std::vector<Tmp> all;
  for (int a = 0; a < agents; ++a) {
    const AdfParams p = random_params(rng);
    const double period = rng.uniform(0.08, 0.3);
    const double offset = rng.uniform(0.0, period);
    Pose pose = rng.pose(-4.0, 4.0);
    for (int k = 0; offset + k * period <= end_s; ++k) {
      all.push_back(Tmp{sample(static_cast<std::uint16_t>(a), offset + k * period, period, p, pose),
                        std::min(offset + (k + 1) * period, end_s)});
      pose.x_m += rng.uniform(-0.3, 0.3);
      pose.y_m += rng.uniform(-0.3, 0.3);
      pose.theta_rad += rng.uniform(-0.3, 0.3);
    }
  }
  std::stable_sort(all.begin(), all.end(), [](const Tmp& x, const Tmp& y) { return x.s.time_s < y.s.time_s; });
  for (const Tmp& t : all) {
    sc.samples.push_back(t.s);
    sc.next_time.push_back(t.next);
  }
  return sc;
}

std::vector<double> truth_at(const GridSpec& grid, const Scene& sc, double decay, double t) {
  std::vector<double> truth(grid.cell_count(), 0.0);
  for (std::size_t k = 0; k < sc.samples.size(); ++k) {
    const double a = sc.samples[k].time_s;
    const double b = std::min(sc.next_time[k], t);
    if (!(b > a)) continue;
    const double w = decay == 0.0 ? b - a : (std::exp(decay * (t - b)) - std::exp(decay * (t - a))) / -decay;
    const std::vector<double> d = adf_on_grid(grid, sc.samples[k].adf);
    for (std::size_t i = 0; i < d.size(); ++i) truth[i] += w * d[i];
  }
  return truth;
}

void out_of_order_never_exceeds_in_order_nor_truth(void** /*state*/) {
  Rng rng(0xe5717e02u);
  const GridSpec grid = test_grid();
  for (int trial = 0; trial < 8; ++trial) {
    const double decay = trial % 2 == 0 ? 0.0 : -0.25;
    const double end_s = 4.0;
    const Scene sc = make_scene(rng, 4, end_s);
    // In order, advancing to each sample's time.
    assert_status(g_a.configure(grid, decay, 1.0), Status::ok);
    for (const CoverageSample& s : sc.samples) {
      assert_status(g_a.advance_to(std::max(g_a.time_s(), s.time_s)), Status::ok);
      const SampleOutcome o = g_a.add_sample(s);
      assert_true(o == SampleOutcome::first || o == SampleOutcome::integrated);
    }
    assert_status(g_a.advance_to(end_s), Status::ok);
    // Out of order: each sample arrives after a random delay of up to 0.6 s (so samples of a
    // source overtake each other), the estimate advancing to each arrival time.
    std::vector<std::pair<double, std::size_t>> arrivals;
    for (std::size_t k = 0; k < sc.samples.size(); ++k) {
      arrivals.emplace_back(sc.samples[k].time_s + rng.uniform(0.0, 0.6), k);
    }
    std::sort(arrivals.begin(), arrivals.end());
    assert_status(g_b.configure(grid, decay, 1.0), Status::ok);
    int stale = 0;
    for (const auto& [arrive, k] : arrivals) {
      assert_status(g_b.advance_to(std::min(std::max(g_b.time_s(), arrive), end_s)), Status::ok);
      if (sc.samples[k].time_s > g_b.time_s()) assert_status(g_b.advance_to(sc.samples[k].time_s), Status::ok);
      stale += g_b.add_sample(sc.samples[k]) == SampleOutcome::stale ? 1 : 0;
    }
    assert_status(g_b.advance_to(end_s), Status::ok);
    assert_true(stale > 0);  // the delivery really was out of order
    // A fully shuffled delivery, after advancing to the end.
    std::vector<std::size_t> order(sc.samples.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    for (std::size_t k = order.size(); k > 1; --k) {
      std::swap(order[k - 1], order[static_cast<std::size_t>(rng.integer(0, static_cast<int>(k) - 1))]);
    }
    assert_status(g_c.configure(grid, decay, 1.0), Status::ok);
    assert_status(g_c.advance_to(end_s), Status::ok);
    for (std::size_t k : order) (void)g_c.add_sample(sc.samples[k]);

    const std::vector<double> in_order = values_of(g_a);
    const std::vector<double> truth = truth_at(grid, sc, decay, end_s);
    assert_at_most(g_a, truth, "in order vs truth");
    assert_at_most(g_b, in_order, "delayed vs in order");
    assert_at_most(g_b, truth, "delayed vs truth");
    assert_at_most(g_c, in_order, "shuffled vs in order");
    assert_at_most(g_c, truth, "shuffled vs truth");
    // In-order delivery with hold = period misses only each agent's last interval: close to
    // the truth somewhere (not vacuous).
    double sum_est = 0.0;
    double sum_truth = 0.0;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      sum_est += in_order[i];
      sum_truth += truth[i];
    }
    assert_true(sum_est > 0.8 * sum_truth);
  }
}

// ---------------------------------------------------------------------------------------------
// 4. Effective coverage (1.10)

void stationary_agent_integrates_n_periods(void** /*state*/) {
  Rng rng(0xe5717e03u);
  const GridSpec grid = test_grid();
  for (int trial = 0; trial < 6; ++trial) {
    const AdfParams p = random_params(rng);
    const Pose pose = rng.pose(-3.0, 3.0);
    const double period = rng.uniform(0.02, 0.5);
    const int n = rng.integer(1, 200);
    const std::vector<double> d = adf_on_grid(grid, PlacedAdf{p, pose});
    assert_status(g_a.configure(grid, 0.0, 1.0), Status::ok);
    for (int k = 0; k <= n; ++k) {
      const double t = k * period;
      assert_status(g_a.advance_to(t), Status::ok);
      const SampleOutcome o = g_a.add_sample(sample(5, t, period, p, pose));
      assert_true(o == (k == 0 ? SampleOutcome::first : SampleOutcome::integrated));
    }
    // I = ∫ d dτ = d·N·T; the sample at N·T has not been credited yet.
    assert_scaled(g_a, d, n * period, kSumSlack, "stationary agent");
    for (std::size_t i = grid.cell_count(); i < kMaxMapCells; ++i) assert_true(g_a.value(i) == 0.0);
  }
}

// ---------------------------------------------------------------------------------------------
// 5. Persistent coverage (1.12)–(1.13)

void persistent_matches_closed_form(void** /*state*/) {
  Rng rng(0xe5717e04u);
  const GridSpec grid = test_grid();
  const int checks[] = {1, 7, 40, 150, 400};
  for (int trial = 0; trial < 4; ++trial) {
    const double delta = -rng.uniform(0.02, 0.6);
    const double period = rng.uniform(0.02, 0.1);
    const AdfParams p = random_params(rng);
    const Pose pose = rng.pose(-3.0, 3.0);
    const std::vector<double> d = adf_on_grid(grid, PlacedAdf{p, pose});
    assert_status(g_a.configure(grid, delta, 1.0), Status::ok);
    std::size_t next_check = 0;
    for (int k = 0; k <= 400; ++k) {
      const double t = k * period;
      assert_status(g_a.advance_to(t), Status::ok);
      (void)g_a.add_sample(sample(5, t, period, p, pose));
      if (next_check < sizeof checks / sizeof checks[0] && k == checks[next_check]) {
        ++next_check;
        // I(t, q) = d(q)·(1 − e^{δt})/(−δ)
        assert_scaled(g_a, d, (1.0 - std::exp(delta * t)) / -delta, 1e-9, "persistent closed form");
      }
    }
    // Pure decay, no samples: e^{δΔt}, in one advance and in ten.
    const std::vector<double> at_end = values_of(g_a);
    const double t_end = g_a.time_s();
    assert_status(g_a.advance_to(t_end + 3.7), Status::ok);
    assert_scaled(g_a, at_end, std::exp(delta * 3.7), kSumSlack, "pure decay, one step");
    for (int j = 1; j <= 10; ++j) assert_status(g_a.advance_to(t_end + 3.7 + 0.25 * j), Status::ok);
    assert_scaled(g_a, at_end, std::exp(delta * (3.7 + 2.5)), kSumSlack, "pure decay, ten steps");
  }
}

void tile_from_the_past_is_decayed_on_merge(void** /*state*/) {
  const GridSpec grid = test_grid();
  const double delta = -0.3;
  const AdfParams p = gaussian(1.0, 1.5, 1.0);
  const Pose pose{0.0, 0.0, 0.5};
  assert_status(g_a.configure(grid, delta, 1.0), Status::ok);
  assert_status(g_a.advance_to(5.0), Status::ok);
  assert_true(g_a.add_sample(sample(1, 0.0, 5.0, p, pose)) == SampleOutcome::first);
  assert_true(g_a.add_sample(sample(1, 5.0, 5.0, p, pose)) == SampleOutcome::integrated);
  assert_status(g_b.configure(grid, delta, 1.0), Status::ok);
  assert_status(g_b.advance_to(8.0), Status::ok);
  static CoverageTile tiles[6];
  int n = 0;
  for (std::int32_t r = 0; r < g_a.tile_rows(); ++r) {
    for (std::int32_t c = 0; c < g_a.tile_cols(); ++c) {
      assert_status(g_a.make_tile(1, c, r, tiles[n]), Status::ok);
      assert_true(tiles[n].time_s == 5.0);
      assert_status(g_b.merge_tile(tiles[n]), Status::ok);
      ++n;
    }
  }
  assert_int_equal(n, 6);  // 40 × 30 cells: 3 × 2 tiles
  assert_status(g_a.advance_to(8.0), Status::ok);  // A's own value, decayed to the same time
  const double age_factor = std::exp(delta * 3.0);
  int nonzero = 0;
  for (const CoverageTile& tile : tiles) {
    for (std::int32_t r = 0; r < kTileSideCells; ++r) {
      for (std::int32_t c = 0; c < kTileSideCells; ++c) {
        const std::int32_t col = tile.tile_col * kTileSideCells + c;
        const std::int32_t row = tile.tile_row * kTileSideCells + r;
        if (col >= grid.cols || row >= grid.rows) continue;
        const std::size_t i = grid.index(col, row);
        const double expected = tile.counts[static_cast<std::size_t>(r * kTileSideCells + c)] *
                                tile.coverage_per_count * age_factor;
        nonzero += expected > 0.0 ? 1 : 0;
        assert_close(g_b.value(i), expected, 0.0, kSumSlack);
        assert_true(g_b.value(i) <= g_a.value(i));  // never above what the sender has now
      }
    }
  }
  assert_true(nonzero > 100);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Values already evaluated

// The raster's values over `block` (0 elsewhere), as the work area holds the own ADF.
std::vector<double> evaluated_over(const AdfRaster& raster, const CellWindow& block, double factor) {
  std::vector<double> values(block.cell_count(), 0.0);
  const CellBuffer buffer{values.data(), block};
  for (std::int32_t row = raster.cells().row_begin; row < raster.cells().row_end; ++row) {
    double* out = buffer.at(raster.cells().col_begin, row);
    raster.values(row, out);
    for (std::int32_t i = 0; i < raster.width(); ++i) out[i] *= factor;
  }
  return values;
}

CellWindow grown_block(const GridSpec& grid, const CellWindow& w, std::int32_t by) {
  return CellWindow{std::max(0, w.col_begin - by), std::min(grid.cols, w.col_end + by), std::max(0, w.row_begin - by),
                    std::min(grid.rows, w.row_end + by)};
}

// A fresh estimate at t = 0.6 s that has seen `first` (and so holds its pose).
void restart_with(CoverageEstimate& e, const GridSpec& grid, double decay, const CoverageSample& first) {
  assert_int_equal(e.configure(grid, decay, 1.0), Status::ok);
  assert_int_equal(e.advance_to(0.6), Status::ok);
  assert_int_equal(e.add_sample(first), SampleOutcome::first);
}

bool any_differs(const CoverageEstimate& x, const CoverageEstimate& y) {
  for (std::size_t i = 0; i < x.grid().cell_count(); ++i) {
    if (x.value(i) != y.value(i)) return true;
  }
  return false;
}

void evaluated_values_give_the_same_bits(void** /*state*/) {
  const GridSpec grid = test_grid();
  Rng rng(0x5a7e0cull);
  int used = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const AdfParams params = random_params(rng);
    // Some poses near or past the map's edge, where the window is clipped by the map.
    const Pose first{rng.uniform(-6.0, 12.0), rng.uniform(-5.0, 9.0), rng.angle()};
    const Pose second{first.x_m + rng.uniform(-0.2, 0.2), first.y_m + rng.uniform(-0.2, 0.2), rng.angle()};
    const CoverageSample s1 = sample(7, 0.5, 0.1, params, first);
    const CoverageSample s2 = sample(7, 0.6, 0.1, params, second);
    const double decay = trial % 3 == 0 ? -0.05 : 0.0;
    for (CoverageEstimate* e : {&g_a, &g_b, &g_c}) restart_with(*e, grid, decay, s1);
    assert_int_equal(g_a.add_sample(s2), SampleOutcome::integrated);

    // As the work area holds it: a raster over a block around the window.
    const dfcov::ctrl::PreparedAdf prepared = dfcov::ctrl::prepare_adf(params, first);
    const CellWindow window = grid.window_of(prepared.window);
    if (window.empty()) continue;
    const CellWindow block = grown_block(grid, window, 2);
    const AdfRaster raster(prepared, grid, block);
    std::vector<double> values = evaluated_over(raster, block, 1.0);
    const EvaluatedAdf held{grid, PlacedAdf{params, first}, raster.cells(), values.data(), block};
    assert_int_equal(g_b.add_sample(s2, &held), SampleOutcome::integrated);
    assert_same(g_a, g_b, "the evaluated values");

    std::vector<double> doubled = evaluated_over(raster, block, 2.0);
    const EvaluatedAdf wrong{grid, PlacedAdf{params, first}, raster.cells(), doubled.data(), block};
    assert_int_equal(g_c.add_sample(s2, &wrong), SampleOutcome::integrated);
    assert_true(any_differs(g_a, g_c));  // they were used
    ++used;

    // Another pose's values, and values of a clipped window: not used.
    Pose off = first;
    off.x_m = std::nextafter(off.x_m, 1e9);
    const EvaluatedAdf other_pose{grid, PlacedAdf{params, off}, raster.cells(), doubled.data(), block};
    restart_with(g_c, grid, decay, s1);
    assert_int_equal(g_c.add_sample(s2, &other_pose), SampleOutcome::integrated);
    assert_same(g_a, g_c, "values of another pose");
    // Values evaluated on another map's grid (its origin one ulp off, or one column more): not used.
    for (int k = 0; k < 2; ++k) {
      GridSpec other_grid = grid;
      if (k == 0) other_grid.origin_x_m = std::nextafter(grid.origin_x_m, 1e9);
      if (k == 1) other_grid.cols = grid.cols + 1;
      const EvaluatedAdf foreign{other_grid, PlacedAdf{params, first}, raster.cells(), doubled.data(), block};
      restart_with(g_c, grid, decay, s1);
      assert_int_equal(g_c.add_sample(s2, &foreign), SampleOutcome::integrated);
      assert_same(g_a, g_c, "values on another grid");
    }
    if (window.col_end - window.col_begin > 2) {
      const CellWindow part{window.col_begin + 1, window.col_end, window.row_begin, window.row_end};
      const AdfRaster clipped(prepared, grid, part);
      std::vector<double> clipped_doubled = evaluated_over(clipped, block, 2.0);
      const EvaluatedAdf partial{grid, PlacedAdf{params, first}, clipped.cells(), clipped_doubled.data(), block};
      restart_with(g_c, grid, decay, s1);
      assert_int_equal(g_c.add_sample(s2, &partial), SampleOutcome::integrated);
      assert_same(g_a, g_c, "values of a clipped window");
    }
  }
  assert_true(used > 250);
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(configure_rejects_bad_parameters),
      cmocka_unit_test(advance_to_refuses_going_back_and_nan),
      cmocka_unit_test(first_sample_credits_nothing),
      cmocka_unit_test(duplicated_and_late_samples_change_nothing),
      cmocka_unit_test(gap_longer_than_hold_credits_only_hold),
      cmocka_unit_test(invalid_samples_are_rejected_and_change_nothing),
      cmocka_unit_test(out_of_order_never_exceeds_in_order_nor_truth),
      cmocka_unit_test(stationary_agent_integrates_n_periods),
      cmocka_unit_test(persistent_matches_closed_form),
      cmocka_unit_test(tile_from_the_past_is_decayed_on_merge),
      cmocka_unit_test(evaluated_values_give_the_same_bits),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
