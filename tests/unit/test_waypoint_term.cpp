// Waypoint guidance (waypoint_term.hpp): the pose gradient α(q − w) of e_w = ½‖q − w‖², and the
// choice of w by find_waypoint over an effective-coverage TaskField that reads an attached
// CoverageEstimate: the closest cell with d* > threshold, outside every claimed ball, none when
// U* is empty, the same answer every time.
//
// Tolerances: waypoint_gradient is a product and a difference of exact binary values, so it is
// compared exactly. find_waypoint is checked against a brute-force scan over the same d* values
// (TaskField::desired), with exact comparisons of squared distances of cell centres.
#include <cmath>

#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/controller/decide/waypoint_search.hpp"
#include "dfcov/controller/decide/waypoint_term.hpp"
#include "dfcov/controller/estimate/coverage_estimate.hpp"
#include "dfcov/controller/task/task_field.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::GridSpec;
using dfcov::Pose;
using dfcov::Span;
using dfcov::Status;
using dfcov::Vec2;
using dfcov::Vec3;
using dfcov::ctrl::AdfKind;
using dfcov::ctrl::CoverageEstimate;
using dfcov::ctrl::CoverageSample;
using dfcov::ctrl::find_waypoint;
using dfcov::ctrl::PlacedAdf;
using dfcov::ctrl::SampleOutcome;
using dfcov::ctrl::TaskField;
using dfcov::ctrl::TaskKind;
using dfcov::ctrl::TaskSpec;

// Both are map-sized: static storage.
TaskField g_task;
CoverageEstimate g_estimate;

constexpr double kRequired = 1.0;   // C*
constexpr double kThreshold = 0.02;  // d* > 0.02·C*: uncovered

// 20 m × 12 m at 1 m: cell centres at half metres.
GridSpec small_grid() { return GridSpec{0.0, 0.0, 1.0, 20, 12}; }

void setup_effective() {
  assert_status(g_task.configure(small_grid()), Status::ok);
  TaskSpec spec;
  spec.kind = TaskKind::effective;
  spec.required_coverage = kRequired;
  assert_status(g_task.set_task(spec), Status::ok);
  assert_status(g_estimate.configure(small_grid(), 0.0, kRequired), Status::ok);
  g_task.attach_estimate(&g_estimate);
}

// A stationary agent (Gaussian A = 1, σ = 1) at `where` for `seconds`: everything within
// √(2 ln(seconds/0.98)) ≈ 3 m (100 s) is covered, the rest of the map is not.
void stationary_agent(std::uint16_t id, const Vec2& where, double t0, double seconds, double sigma = 1.0) {
  CoverageSample s;
  s.source_id = id;
  s.hold_s = seconds;
  s.adf.params.kind = AdfKind::gaussian;
  s.adf.params.amplitude = 1.0;
  s.adf.params.sigma_x_m = s.adf.params.sigma_y_m = sigma;
  s.adf.pose = Pose{where.x(), where.y(), 0.0};
  assert_status(g_estimate.advance_to(t0), Status::ok);
  s.time_s = t0;
  assert_true(g_estimate.add_sample(s) == SampleOutcome::first);
  assert_status(g_estimate.advance_to(t0 + seconds), Status::ok);
  s.time_s = t0 + seconds;
  assert_true(g_estimate.add_sample(s) == SampleOutcome::integrated);
}

bool uncovered(std::int32_t col, std::int32_t row) {
  const GridSpec& g = g_task.grid();
  return g_task.desired(g.index(col, row), g.cell_centre(col, row)) > kThreshold;
}

bool excluded(const Vec2& q, Span<const Vec2> claimed, double exclusion_m) {
  for (const Vec2& c : claimed) {
    if ((q - c).squaredNorm() < exclusion_m * exclusion_m) return true;
  }
  return false;
}

// The smallest squared distance from `from` to a candidate, or −1 when there is none.
double best_candidate2(const Vec2& from, Span<const Vec2> claimed, double exclusion_m) {
  const GridSpec& g = g_task.grid();
  double best = -1.0;
  for (std::int32_t row = 0; row < g.rows; ++row) {
    for (std::int32_t col = 0; col < g.cols; ++col) {
      const Vec2 q = g.cell_centre(col, row);
      if (!uncovered(col, row) || excluded(q, claimed, exclusion_m)) continue;
      const double d2 = (q - from).squaredNorm();
      if (best < 0.0 || d2 < best) best = d2;
    }
  }
  return best;
}

// `w` is a cell centre, a candidate, and as close as the closest candidate.
void check_is_closest(const Vec2& from, const Vec2& w, Span<const Vec2> claimed, double exclusion_m) {
  const GridSpec& g = g_task.grid();
  const auto col = static_cast<std::int32_t>(std::floor(w.x()));
  const auto row = static_cast<std::int32_t>(std::floor(w.y()));
  assert_true(col >= 0 && col < g.cols && row >= 0 && row < g.rows);
  assert_true(w == g.cell_centre(col, row));
  assert_true(uncovered(col, row));
  assert_false(excluded(w, claimed, exclusion_m));
  const double best = best_candidate2(from, claimed, exclusion_m);
  assert_true(best >= 0.0);
  assert_true((w - from).squaredNorm() == best);
}

void gradient_is_gain_times_offset(void** /*state*/) {
  const Vec3 g = dfcov::ctrl::waypoint_gradient(Pose{3.0, 4.0, 0.7}, Vec2(1.0, -2.0), 2.5);
  assert_true(g == Vec3(5.0, 15.0, 0.0));
  // At the waypoint, and with zero gain, nothing pulls.
  assert_true(dfcov::ctrl::waypoint_gradient(Pose{1.0, -2.0, 3.0}, Vec2(1.0, -2.0), 2.5) == Vec3::Zero());
  assert_true(dfcov::ctrl::waypoint_gradient(Pose{3.0, 4.0, -1.0}, Vec2(1.0, -2.0), 0.0).isZero(0.0));
  // θ never matters.
  const Vec3 a = dfcov::ctrl::waypoint_gradient(Pose{-7.5, 2.25, 0.0}, Vec2(0.5, 0.5), 0.75);
  const Vec3 b = dfcov::ctrl::waypoint_gradient(Pose{-7.5, 2.25, 2.9}, Vec2(0.5, 0.5), 0.75);
  assert_true(a == b);
  assert_true(a.z() == 0.0);
  assert_true(a == Vec3(-6.0, 1.3125, 0.0));
}

void closest_uncovered_cell_is_chosen(void** /*state*/) {
  setup_effective();
  const Vec2 agent(5.5, 5.5);
  stationary_agent(1, agent, 0.0, 100.0);
  // The agent's own cell is covered, the far corner is not: U* is a proper subset.
  assert_false(uncovered(5, 5));
  assert_true(uncovered(19, 11));

  Vec2 w(-1.0, -1.0);
  assert_true(find_waypoint(g_task, agent, kThreshold, Span<const Vec2>(), 0.0, w));
  check_is_closest(agent, w, Span<const Vec2>(), 0.0);
  // Outside the covered disc (≈ 3 m), not far beyond it.
  assert_true((w - agent).norm() > 2.5 && (w - agent).norm() < 4.5);

  // From elsewhere: still the closest candidate from there.
  const Vec2 elsewhere(16.2, 3.7);
  Vec2 w2;
  assert_true(find_waypoint(g_task, elsewhere, kThreshold, Span<const Vec2>(), 0.0, w2));
  check_is_closest(elsewhere, w2, Span<const Vec2>(), 0.0);
}

void claimed_balls_are_avoided(void** /*state*/) {
  setup_effective();
  const Vec2 agent(5.5, 5.5);
  stationary_agent(1, agent, 0.0, 100.0);
  Vec2 first;
  assert_true(find_waypoint(g_task, agent, kThreshold, Span<const Vec2>(), 0.0, first));

  for (double exclusion : {1.0, 3.0, 6.0}) {
    const Vec2 claims[] = {first};
    Vec2 w;
    assert_true(find_waypoint(g_task, agent, kThreshold, Span<const Vec2>(claims), exclusion, w));
    assert_true((w - first).norm() >= exclusion);
    check_is_closest(agent, w, Span<const Vec2>(claims), exclusion);
  }
  // Two claims.
  const Vec2 claims[] = {first, Vec2(12.5, 5.5)};
  Vec2 w;
  assert_true(find_waypoint(g_task, agent, kThreshold, Span<const Vec2>(claims), 4.0, w));
  assert_true((w - claims[0]).norm() >= 4.0 && (w - claims[1]).norm() >= 4.0);
  check_is_closest(agent, w, Span<const Vec2>(claims), 4.0);

  // A claim covering the whole map leaves nothing.
  const Vec2 centre[] = {Vec2(10.0, 6.0)};
  assert_false(find_waypoint(g_task, agent, kThreshold, Span<const Vec2>(centre), 12.0, w));
}

void nothing_is_found_when_everything_is_covered(void** /*state*/) {
  setup_effective();
  // A broad source (σ = 20 m, window ±80 m) held long enough to cover every cell.
  stationary_agent(2, Vec2(10.0, 6.0), 0.0, 100.0, 20.0);
  const GridSpec& g = g_task.grid();
  for (std::int32_t row = 0; row < g.rows; ++row) {
    for (std::int32_t col = 0; col < g.cols; ++col) assert_false(uncovered(col, row));
  }
  Vec2 w;
  assert_false(find_waypoint(g_task, Vec2(3.0, 3.0), kThreshold, Span<const Vec2>(), 0.0, w));

  // With nothing covered, a threshold of C* (d* ≤ C* always) also leaves U* empty.
  setup_effective();
  assert_false(find_waypoint(g_task, Vec2(3.0, 3.0), kRequired, Span<const Vec2>(), 0.0, w));
  assert_true(find_waypoint(g_task, Vec2(3.0, 3.0), kRequired * 0.999, Span<const Vec2>(), 0.0, w));
}

void ties_are_broken_the_same_way_every_time(void** /*state*/) {
  setup_effective();
  // Nothing covered, from a cell corner: four cell centres are equally close.
  const Vec2 corner(5.0, 5.0);
  Vec2 w;
  assert_true(find_waypoint(g_task, corner, kThreshold, Span<const Vec2>(), 0.0, w));
  const bool tied = w == Vec2(4.5, 4.5) || w == Vec2(5.5, 4.5) || w == Vec2(4.5, 5.5) || w == Vec2(5.5, 5.5);
  assert_true(tied);
  for (int i = 0; i < 5; ++i) {
    Vec2 again(-9.0, -9.0);
    assert_true(find_waypoint(g_task, corner, kThreshold, Span<const Vec2>(), 0.0, again));
    assert_true(again == w);
  }
  // Excluding the winner alone (a ball of 0.1 m) moves the choice to another of the four.
  const Vec2 claims[] = {w};
  Vec2 next;
  assert_true(find_waypoint(g_task, corner, kThreshold, Span<const Vec2>(claims), 0.1, next));
  assert_true(next != w);
  assert_true((next - corner).squaredNorm() == (w - corner).squaredNorm());
  Vec2 next_again;
  assert_true(find_waypoint(g_task, corner, kThreshold, Span<const Vec2>(claims), 0.1, next_again));
  assert_true(next_again == next);
}

}  // namespace

// The controller's indexed search (waypoint_search.hpp) against the full scan, while coverage
// grows (effective) and fades (persistent): the same answer up to ties (the same distance), and
// once the map is mostly covered, far fewer blocks visited than the map has.
dfcov::ctrl::WaypointSearch g_search;

void indexed_search_finds_as_near_a_cell_as_the_full_scan(void** /*state*/) {
  const GridSpec grid{0.0, 0.0, 1.0, 70, 50};  // 5 × 4 blocks of 16 × 16, the last ones partial
  for (const double decay : {0.0, -0.02}) {
    assert_status(g_task.configure(grid), Status::ok);
    TaskSpec spec;
    spec.kind = decay < 0.0 ? TaskKind::persistent : TaskKind::effective;
    spec.required_coverage = kRequired;
    spec.decay_rate_per_s = decay;
    assert_status(g_task.set_task(spec), Status::ok);
    assert_status(g_estimate.configure(grid, decay, kRequired), Status::ok);
    g_task.attach_estimate(&g_estimate);
    g_search.reset();
    dfcov::test::Rng rng(decay < 0.0 ? 8 : 7);
    double t = 0.0;
    int fewer = 0;
    for (int round = 0; round < 32; ++round) {  // one source each: the estimate tracks 33
      // Cover a patch, let time pass (persistent: coverage fades meanwhile).
      stationary_agent(static_cast<std::uint16_t>(round + 1), Vec2(rng.uniform(0.0, 70.0), rng.uniform(0.0, 50.0)), t,
                       rng.uniform(50.0, 400.0), rng.uniform(2.0, 6.0));
      t = g_estimate.time_s() + rng.uniform(0.0, 20.0);
      assert_status(g_estimate.advance_to(t), Status::ok);
      const Vec2 from(rng.uniform(-5.0, 75.0), rng.uniform(-5.0, 55.0));
      const Vec2 claim(rng.uniform(0.0, 70.0), rng.uniform(0.0, 50.0));
      const Span<const Vec2> claims(&claim, rng.chance(0.5) ? 1 : 0);
      Vec2 full = Vec2::Zero();
      Vec2 indexed = Vec2::Zero();
      const bool found_full = find_waypoint(g_task, from, kThreshold, claims, 6.0, full);
      const bool found_indexed = g_search.find(g_task, from, kThreshold, claims, 6.0, t, indexed);
      assert_int_equal(found_full, found_indexed);
      if (found_full) assert_close((indexed - from).norm(), (full - from).norm(), 0.0, 1e-12);
      if (g_search.blocks_scanned() < 20) ++fewer;
    }
    print_message("decay %.2f: %d of 32 searches visited fewer than all 20 blocks\n", decay, fewer);
    assert_true(fewer > 16);
  }
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(gradient_is_gain_times_offset),
      cmocka_unit_test(closest_uncovered_cell_is_chosen),
      cmocka_unit_test(claimed_balls_are_avoided),
      cmocka_unit_test(nothing_is_found_when_everything_is_covered),
      cmocka_unit_test(ties_are_broken_the_same_way_every_time),
      cmocka_unit_test(indexed_search_finds_as_near_a_cell_as_the_full_scan),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
