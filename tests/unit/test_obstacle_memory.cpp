// The obstacle memory (sense/obstacle_memory.hpp): returns become world points where the beams
// say; close returns merge into one (newest position and time); beams erase what they see
// through and nothing they end on; points time out; a full memory gives up its farthest point;
// occupied cells are reported once a point has settled; and a bad scan changes nothing.
//
// Scans are built by hand with the sensor facing along an axis and beams at multiples of π/2,
// so every point's position is known exactly (to the rounding of cos(π/2) ≈ 6e-17).
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "dfcov/controller/sense/obstacle_memory.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::GridSpec;
using dfcov::kPi;
using dfcov::Pose;
using dfcov::Status;
using dfcov::Vec2;
using dfcov::ctrl::kMaxObstaclePoints;
using dfcov::ctrl::kMaxScanBeams;
using dfcov::ctrl::ObstacleMemory;
using dfcov::ctrl::ObstacleMemoryParams;
using dfcov::ctrl::ObstaclePoint;
using dfcov::ctrl::ProximityScan;
using dfcov::ctrl::ScanUpdate;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kNoReturn = -1.0;

// A 40 m × 40 m map of 1 m cells with its origin at (−20, −20).
GridSpec map() { return GridSpec{-20.0, -20.0, 1.0, 40, 40}; }

ObstacleMemoryParams params(double static_after_s = 0.0) {
  ObstacleMemoryParams p;
  p.resolution_m = 0.1;
  p.erase_width_m = 0.05;
  p.timeout_s = 10.0;
  p.static_after_s = static_after_s;
  return p;
}

// Beams given as (bearing, range); a range of kNoReturn is free space.
ProximityScan scan_at(double t_s, const Pose& pose, std::initializer_list<std::pair<double, double>> beams,
                      double max_range_m = 5.0) {
  ProximityScan s;
  s.agent_id = 3;
  s.time_s = t_s;
  s.sensor_pose = pose;
  s.max_range_m = max_range_m;
  for (const auto& [bearing, range] : beams) {
    dfcov::ctrl::ScanBeam& b = s.beams[s.count++];
    b.bearing_rad = bearing;
    b.returned = range != kNoReturn;
    b.range_m = b.returned ? range : 0.0;
  }
  return s;
}

void configure(ObstacleMemory& memory, const ObstacleMemoryParams& p = params()) {
  assert_status(memory.configure(p, map()), Status::ok);
}

// The remembered point nearest q, which must lie within tol of it.
const ObstaclePoint& point_at(const ObstacleMemory& memory, const Vec2& q, double tol = 1e-12) {
  const ObstaclePoint* best = nullptr;
  for (const ObstaclePoint& p : memory.points()) {
    if (best == nullptr || (p.position - q).norm() < (best->position - q).norm()) best = &p;
  }
  assert_non_null(best);
  assert_vec_close(best->position, q, tol, 0.0);
  return *best;
}

bool remembers(const ObstacleMemory& memory, const Vec2& q, double tol = 1e-9) {
  for (const ObstaclePoint& p : memory.points()) {
    if ((p.position - q).norm() <= tol) return true;
  }
  return false;
}

void returns_become_world_points(void** /*state*/) {
  ObstacleMemory memory;
  configure(memory);
  // Facing +y from (1, 2): ahead is +y, left −x, behind −y, right +x.
  ScanUpdate u;
  assert_status(memory.add_scan(scan_at(0.0, Pose{1.0, 2.0, kPi / 2},
                                        {{0.0, 3.0}, {kPi / 2, 1.5}, {kPi, 2.0}, {-kPi / 2, kNoReturn}}),
                                &u),
                Status::ok);
  assert_int_equal(memory.points().size(), 3);
  assert_int_equal(u.added, 3);
  assert_int_equal(u.merged + u.erased + u.forgotten + u.dropped + u.replaced, 0);
  assert_true(point_at(memory, Vec2(1.0, 5.0)).seen_s == 0.0);
  point_at(memory, Vec2(-0.5, 2.0));
  point_at(memory, Vec2(1.0, 0.0));
}

void close_returns_merge_into_the_newest(void** /*state*/) {
  ObstacleMemory memory;
  configure(memory);
  const Pose origin{0.0, 0.0, 0.0};
  assert_status(memory.add_scan(scan_at(0.0, origin, {{0.0, 3.0}})), Status::ok);
  // 0.09 m away (< resolution): the same point, moved to the newest return and time.
  ScanUpdate u;
  assert_status(memory.add_scan(scan_at(0.5, origin, {{0.0, 3.09}}), &u), Status::ok);
  assert_int_equal(u.merged, 1);
  assert_int_equal(memory.points().size(), 1);
  const ObstaclePoint& p = point_at(memory, Vec2(3.09, 0.0));
  assert_true(p.seen_s == 0.5);
  // 0.12 m to the side of it (a beam 0.04 rad off, passing 0.12 m from it): a second point.
  assert_status(memory.add_scan(scan_at(1.0, origin, {{0.04, 3.09}}), &u), Status::ok);
  assert_int_equal(u.added, 1);
  assert_int_equal(u.erased, 0);
  assert_int_equal(memory.points().size(), 2);
  // Two returns of one scan 0.05 m apart are one point.
  ObstacleMemory other;
  configure(other);
  assert_status(other.add_scan(scan_at(0.0, origin, {{kPi / 2, 2.0}, {kPi / 2 + 0.025, 2.0}})), Status::ok);
  assert_int_equal(other.points().size(), 1);
}

// A beam erases the points it passes within erase_width_m of, up to resolution_m short of its
// own return; no-return beams clear their whole range; nothing behind the sensor is touched.
void beams_erase_what_they_see_through(void** /*state*/) {
  const Pose origin{0.0, 0.0, 0.0};
  ObstacleMemory memory;
  configure(memory);
  assert_status(memory.add_scan(scan_at(0.0, Pose{3.0, 2.0, -kPi / 2}, {{0.0, 2.0}, {kPi / 2, 3.04}, {-kPi / 2, 1.0}})),
                Status::ok);
  // Points at (3, 0), (6.04, 2) and (2, 2).
  assert_int_equal(memory.points().size(), 3);

  // Along +x from the origin: a return at 3.05 keeps (3, 0) (it lies within resolution of
  // the return, merged into it), then free space along +y clears nothing of them.
  ScanUpdate u;
  assert_status(memory.add_scan(scan_at(1.0, origin, {{0.0, 3.05}, {kPi / 2, kNoReturn}}), &u), Status::ok);
  assert_int_equal(u.erased, 0);
  assert_int_equal(u.merged, 1);
  assert_true(remembers(memory, Vec2(3.05, 0.0)));

  // A return at 3.2 along +x: (3.05, 0) is 0.15 before it, seen through, so erased.
  assert_status(memory.add_scan(scan_at(2.0, origin, {{0.0, 3.2}}), &u), Status::ok);
  assert_int_equal(u.erased, 1);
  assert_false(remembers(memory, Vec2(3.05, 0.0)));
  assert_true(remembers(memory, Vec2(3.2, 0.0)));

  // From (0, 1.96) along +x with no return: (2, 2) and (4.54, 2) are 0.04 across the beam
  // (< 0.05) and within its 5 m: erased. From (0, 1.94) they are 0.06 across and stay.
  ObstacleMemory kept;
  configure(kept);
  assert_status(kept.add_scan(scan_at(0.0, Pose{3.0, 2.0, -kPi / 2}, {{kPi / 2, 1.54}, {-kPi / 2, 1.0}})), Status::ok);
  assert_status(kept.add_scan(scan_at(1.0, Pose{0.0, 1.94, 0.0}, {{0.0, kNoReturn}}), &u), Status::ok);
  assert_int_equal(u.erased, 0);
  assert_status(kept.add_scan(scan_at(2.0, Pose{0.0, 1.96, 0.0}, {{0.0, kNoReturn}}), &u), Status::ok);
  assert_int_equal(u.erased, 2);
  assert_int_equal(kept.points().size(), 0);

  // Behind the sensor and beyond the range nothing is erased.
  ObstacleMemory behind;
  configure(behind);
  assert_status(behind.add_scan(scan_at(0.0, origin, {{kPi, 1.0}, {0.0, 4.9}})), Status::ok);
  assert_status(behind.add_scan(scan_at(1.0, Pose{0.0, 0.0, 0.0}, {{0.0, kNoReturn}}, 4.0), &u), Status::ok);
  assert_int_equal(u.erased, 0);
  assert_int_equal(behind.points().size(), 2);
}

void points_not_seen_for_the_timeout_are_forgotten(void** /*state*/) {
  ObstacleMemory memory;
  configure(memory);
  const Pose origin{0.0, 0.0, 0.0};
  assert_status(memory.add_scan(scan_at(0.0, origin, {{0.0, 3.0}})), Status::ok);
  assert_status(memory.add_scan(scan_at(4.0, origin, {{kPi / 2, 3.0}})), Status::ok);
  assert_int_equal(memory.points().size(), 2);
  ScanUpdate u;
  assert_status(memory.add_scan(scan_at(10.0, origin, {}), &u), Status::ok);  // exactly the timeout: kept
  assert_int_equal(u.forgotten, 0);
  assert_status(memory.add_scan(scan_at(10.01, origin, {}), &u), Status::ok);
  assert_int_equal(u.forgotten, 1);
  assert_false(remembers(memory, Vec2(3.0, 0.0)));
  assert_int_equal(memory.forget(14.0), 0);
  assert_int_equal(memory.forget(14.5), 1);
  assert_int_equal(memory.points().size(), 0);
}

// Fill the memory with points on rings round the origin, all farther than 1 m, then: a nearer
// return takes the farthest point's place; a return farther than every point is dropped.
void a_full_memory_gives_up_its_farthest_point(void** /*state*/) {
  ObstacleMemory memory;
  configure(memory);
  const Pose origin{0.0, 0.0, 0.0};
  // Ring i (2 + 0.5·i m) holds points i·B ... (i + 1)·B − 1, B beams a scan. The outer rings
  // go in first: a nearer ring's beams end before the points behind them, so erase nothing.
  const std::size_t rings = (kMaxObstaclePoints + kMaxScanBeams - 1) / kMaxScanBeams;
  for (std::size_t ring = rings; ring-- > 0;) {
    ProximityScan s = scan_at(0.0, origin, {}, 20.0);
    for (std::size_t k = 0; k < kMaxScanBeams && ring * kMaxScanBeams + k < kMaxObstaclePoints; ++k) {
      dfcov::ctrl::ScanBeam& b = s.beams[s.count++];
      b.bearing_rad = -kPi + 2.0 * kPi * static_cast<double>(k) / kMaxScanBeams + 0.01 * static_cast<double>(ring);
      b.range_m = 2.0 + 0.5 * static_cast<double>(ring);
      b.returned = true;
    }
    ScanUpdate u;
    assert_status(memory.add_scan(s, &u), Status::ok);
    assert_int_equal(u.erased + u.merged + u.dropped, 0);
  }
  assert_int_equal(memory.points().size(), kMaxObstaclePoints);
  const double farthest_m = 2.0 + 0.5 * static_cast<double>(rings - 1);

  // One return nearer than all; along a bearing between two ring beams, so it erases nothing.
  ScanUpdate u;
  ProximityScan near = scan_at(1.0, origin, {{-kPi + kPi / kMaxScanBeams, 1.0}}, 20.0);
  assert_status(memory.add_scan(near, &u), Status::ok);
  assert_int_equal(u.replaced, 1);
  assert_int_equal(u.erased, 0);
  assert_int_equal(memory.points().size(), kMaxObstaclePoints);
  double largest = 0.0;
  std::size_t at_farthest = 0;
  for (const ObstaclePoint& p : memory.points()) {
    largest = std::fmax(largest, p.position.norm());
    at_farthest += std::fabs(p.position.norm() - farthest_m) < 1e-9 ? 1 : 0;
  }
  assert_true(remembers(memory, 1.0 * Vec2(std::cos(-kPi + kPi / kMaxScanBeams), std::sin(-kPi + kPi / kMaxScanBeams))));
  assert_close(largest, farthest_m, 1e-9, 0.0);
  const std::size_t on_last_ring = kMaxObstaclePoints - kMaxScanBeams * (rings - 1);
  assert_int_equal(at_farthest, on_last_ring - 1);

  // A return beyond every point is the least useful: dropped, nothing replaced. Its beam runs
  // midway between the ring beams and clear of the near point, so it erases nothing.
  ProximityScan far = scan_at(2.0, origin, {{-kPi + 3.0 * kPi / kMaxScanBeams, 19.0}}, 20.0);
  assert_status(memory.add_scan(far, &u), Status::ok);
  assert_int_equal(u.erased, 0);
  assert_int_equal(u.dropped, 1);
  assert_int_equal(u.replaced + u.added, 0);
  assert_int_equal(memory.points().size(), kMaxObstaclePoints);
}

// Every kind of garbage is refused with its Status, and the memory is exactly as before.
void bad_scans_are_rejected_and_nothing_is_lost(void** /*state*/) {
  ObstacleMemory memory;
  assert_status(memory.add_scan(scan_at(0.0, Pose{}, {{0.0, 1.0}})), Status::not_configured);
  configure(memory);
  const Pose origin{0.0, 0.0, 0.0};
  assert_status(memory.add_scan(scan_at(5.0, origin, {{0.0, 3.0}, {kPi / 2, 2.0}})), Status::ok);
  const std::vector<ObstaclePoint> before(memory.points().begin(), memory.points().end());
  const std::size_t occupied_before = memory.newly_occupied_cells().size();

  struct Case {
    ProximityScan scan;
    Status expected;
  };
  std::vector<Case> cases;
  const auto good = [&] { return scan_at(6.0, origin, {{0.0, kNoReturn}, {kPi / 2, kNoReturn}, {kPi, 1.0}}); };
  ProximityScan s = good();
  s.beams[2].range_m = kNaN;
  cases.push_back({s, Status::not_finite});
  s = good();
  s.beams[0].bearing_rad = kNaN;
  cases.push_back({s, Status::not_finite});
  s = good();
  s.sensor_pose.x_m = kNaN;
  cases.push_back({s, Status::not_finite});
  s = good();
  s.time_s = std::numeric_limits<double>::infinity();
  cases.push_back({s, Status::not_finite});
  s = good();
  s.max_range_m = kNaN;
  cases.push_back({s, Status::not_finite});
  s = good();
  s.max_range_m = 0.0;
  cases.push_back({s, Status::invalid_argument});
  s = good();
  s.beams[2].range_m = -0.1;
  cases.push_back({s, Status::invalid_argument});
  s = good();
  s.beams[2].range_m = 5.01;
  cases.push_back({s, Status::invalid_argument});
  s = good();
  s.count = static_cast<std::uint8_t>(kMaxScanBeams + 1);
  cases.push_back({s, Status::capacity_exceeded});
  s = good();
  s.time_s = 4.99;  // older than the last scan
  cases.push_back({s, Status::invalid_argument});

  for (const Case& c : cases) {
    assert_status(memory.add_scan(c.scan), c.expected);
    assert_int_equal(memory.points().size(), before.size());
    // Field by field: the struct has alignment padding (Eigen's 16-byte Vec2), whose bytes
    // are not part of the value.
    for (std::size_t i = 0; i < before.size(); ++i) {
      const ObstaclePoint& now = memory.points()[i];
      assert_true(now.position == before[i].position && now.seen_s == before[i].seen_s &&
                  now.anchor == before[i].anchor && now.anchored_s == before[i].anchored_s);
    }
    assert_int_equal(memory.newly_occupied_cells().size(), occupied_before);
  }
  // A NaN in a beam that is not used (past count) is not garbage.
  s = good();
  s.beams[kMaxScanBeams - 1].range_m = kNaN;
  s.beams[kMaxScanBeams - 1].returned = true;
  assert_status(memory.add_scan(s), Status::ok);
}

// static_after_s = 0: a cell is reported at the first return inside it, once.
void occupied_cells_are_reported_once(void** /*state*/) {
  ObstacleMemory memory;
  configure(memory);
  const Pose origin{0.5, 0.5, 0.0};
  // Returns at (3.0, 0.5) → cell (23, 20) and (0.5, −1.5) → cell (20, 18).
  assert_status(memory.add_scan(scan_at(0.0, origin, {{0.0, 2.5}, {-kPi / 2, 2.0}})), Status::ok);
  const GridSpec g = map();
  assert_int_equal(memory.newly_occupied_cells().size(), 2);
  assert_int_equal(memory.newly_occupied_cells()[0], g.index(23, 20));
  assert_int_equal(memory.newly_occupied_cells()[1], g.index(20, 18));
  assert_true(memory.occupied(g.index(23, 20)));
  assert_false(memory.occupied(g.index(22, 20)));
  assert_int_equal(memory.occupied_count(), 2);
  memory.clear_newly_occupied_cells();
  assert_int_equal(memory.newly_occupied_cells().size(), 0);
  // Seen again (merged), and a new point at (3.09, 0.76) in the same cell: nothing new.
  assert_status(memory.add_scan(scan_at(0.1, origin, {{0.0, 2.52}, {0.1, 2.6}})), Status::ok);
  assert_int_equal(memory.points().size(), 3);
  assert_int_equal(memory.newly_occupied_cells().size(), 0);
  assert_int_equal(memory.occupied_count(), 2);
  ObstacleMemory outside;
  configure(outside);
  assert_status(outside.add_scan(scan_at(0.0, Pose{19.5, 0.0, 0.0}, {{0.0, 1.0}})), Status::ok);
  assert_int_equal(outside.points().size(), 1);
  assert_int_equal(outside.newly_occupied_cells().size(), 0);
}

// static_after_s = 1: a point must stay within resolution of one place for 1 s; one that
// creeps 0.08 m per 0.1 s scan (a moving obstacle at 0.8 m/s) never marks a cell.
void only_settled_points_mark_cells(void** /*state*/) {
  ObstacleMemory still;
  configure(still, params(1.0));
  const Pose origin{0.5, 0.5, 0.0};
  for (int k = 0; k <= 10; ++k) {
    assert_status(still.add_scan(scan_at(0.1 * k, origin, {{0.0, 2.5 + 0.001 * (k % 3)}})), Status::ok);
    // Settled for 0.1·k s: the cell appears at t = 1.0 s (k = 10), not before.
    assert_int_equal(still.newly_occupied_cells().size(), k < 10 ? 0 : 1);
  }
  assert_int_equal(still.points().size(), 1);

  ObstacleMemory moving;
  configure(moving, params(1.0));
  for (int k = 0; k <= 50; ++k) {
    assert_status(moving.add_scan(scan_at(0.1 * k, Pose{0.5, -8.0, kPi / 2}, {{0.0, 0.5 + 0.08 * k}}, 10.0)),
                  Status::ok);
  }
  assert_int_equal(moving.points().size(), 1);  // followed, one point
  assert_int_equal(moving.newly_occupied_cells().size(), 0);
}

void nearby_queries(void** /*state*/) {
  ObstacleMemory memory;
  configure(memory);
  const Pose origin{0.0, 0.0, 0.0};
  assert_status(memory.add_scan(scan_at(0.0, origin, {{0.0, 2.0}, {kPi / 2, 1.0}, {kPi, 4.0}})), Status::ok);
  dfcov::FixedVector<Vec2, kMaxObstaclePoints> positions;
  memory.positions_near(Vec2(0.0, 0.0), 2.0, positions);  // strictly inside: (2, 0) is not
  assert_int_equal(positions.size(), 1);
  assert_vec_close(positions[0], Vec2(0.0, 1.0), 1e-12, 0.0);
  memory.positions_near(Vec2(0.0, 0.0), 2.0001, positions);
  assert_int_equal(positions.size(), 2);

  // Seen at t = 0, asked at t = 2 with obstacles up to 0.5 m/s: each may be 1 m nearer.
  dfcov::FixedVector<ObstaclePoint, kMaxObstaclePoints> points;
  memory.points_near(Vec2(0.0, 0.0), 1.01, 2.0, 0.5, points);
  assert_int_equal(points.size(), 2);  // (0, 1) and (2, 0); (−4, 0) is still 3 m off
  memory.points_near(Vec2(0.0, 0.0), 0.99, 2.0, 0.5, points);
  assert_int_equal(points.size(), 1);
  memory.points_near(Vec2(0.0, 0.0), 3.01, 2.0, 0.5, points);
  assert_int_equal(points.size(), 3);
  memory.points_near(Vec2(0.0, 0.0), 1.01, 2.0, 0.0, points);  // no motion: plain distance
  assert_int_equal(points.size(), 1);
}

void configure_rejects_bad_params(void** /*state*/) {
  ObstacleMemory memory;
  ObstacleMemoryParams p = params();
  assert_status(memory.configure(p, map()), Status::ok);
  p.erase_width_m = 0.06;  // > resolution/2: could erase a wall it runs along
  assert_status(memory.configure(p, map()), Status::invalid_argument);
  p = params();
  p.resolution_m = 0.0;
  assert_status(memory.configure(p, map()), Status::invalid_argument);
  p = params();
  p.timeout_s = 0.0;
  assert_status(memory.configure(p, map()), Status::invalid_argument);
  p = params();
  p.static_after_s = -1.0;
  assert_status(memory.configure(p, map()), Status::invalid_argument);
  p = params();
  p.timeout_s = kNaN;
  assert_status(memory.configure(p, map()), Status::not_finite);
  assert_status(memory.configure(params(), GridSpec{0.0, 0.0, 1.0, 0, 10}), Status::invalid_argument);
  // A failed configure leaves it unconfigured.
  assert_status(memory.add_scan(scan_at(0.0, Pose{}, {})), Status::not_configured);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(returns_become_world_points),
      cmocka_unit_test(close_returns_merge_into_the_newest),
      cmocka_unit_test(beams_erase_what_they_see_through),
      cmocka_unit_test(points_not_seen_for_the_timeout_are_forgotten),
      cmocka_unit_test(a_full_memory_gives_up_its_farthest_point),
      cmocka_unit_test(bad_scans_are_rejected_and_nothing_is_lost),
      cmocka_unit_test(occupied_cells_are_reported_once),
      cmocka_unit_test(only_settled_points_mark_cells),
      cmocka_unit_test(nearby_queries),
      cmocka_unit_test(configure_rejects_bad_params),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
