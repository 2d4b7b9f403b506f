// The simulated proximity sensor (host_sim/world/proximity_sensor.hpp): its cadence in a
// stepped run, its beam bearings, exact returns without noise, the noise's mean, spread and
// repeatability, moving obstacles seen where they are, and its scans feeding a controller's
// obstacle memory (sense/obstacle_memory.hpp): every remembered point lies on a real surface.
#include <cmath>
#include <vector>

#include "dfcov/controller/sense/obstacle_memory.hpp"
#include "world/proximity_sensor.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Box;
using dfcov::GridSpec;
using dfcov::kPi;
using dfcov::Pose;
using dfcov::Status;
using dfcov::Vec2;
using dfcov::ctrl::ProximityScan;
using dfcov::sim::circle_shape;
using dfcov::sim::MotionKind;
using dfcov::sim::ObstacleSpec;
using dfcov::sim::ObstacleWorld;
using dfcov::sim::ProximitySensor;
using dfcov::sim::rectangle_shape;
using dfcov::sim::SensorSpec;

const Box kArea{-20.0, -20.0, 20.0, 20.0};

ObstacleSpec fixed(dfcov::sim::ObstacleShape shape) {
  ObstacleSpec s;
  s.shape = std::move(shape);
  return s;
}

SensorSpec exact(std::int32_t beams, double fov_deg = 360.0) {
  SensorSpec s;
  s.beams = beams;
  s.fov_deg = fov_deg;
  s.noise_m = 0.0;
  return s;
}

// Steps of `period_s` from 0 to `until_s`: the times at which a scan was taken.
std::vector<double> scan_times(SensorSpec spec, double period_s, double until_s) {
  const ObstacleWorld world({}, kArea);
  ProximitySensor sensor(spec, 1, world);
  std::vector<double> times;
  for (int step = 0; step * period_s <= until_s + 1e-9; ++step) {
    const double t = step * period_s;
    if (sensor.scan_due(t)) {
      (void)sensor.scan(Pose{}, t);
      times.push_back(t);
    }
  }
  return times;
}

void scans_come_at_the_rate(void** /*state*/) {
  // 10 Hz in 50 ms steps: every other step.
  SensorSpec s = exact(4);
  const std::vector<double> every_other = scan_times(s, 0.05, 1.0);
  assert_int_equal(every_other.size(), 11);
  for (std::size_t k = 0; k < every_other.size(); ++k) assert_close(every_other[k], 0.1 * k, 1e-12, 0.0);
  // 3 Hz in 100 ms steps: at the first step at or after k/3, and no drift: 0, 0.4, 0.7, 1.0, 1.4.
  s.rate_hz = 3.0;
  const std::vector<double> thirds = scan_times(s, 0.1, 1.5);
  const double expected[] = {0.0, 0.4, 0.7, 1.0, 1.4};
  assert_int_equal(thirds.size(), 5);
  for (std::size_t k = 0; k < 5; ++k) assert_close(thirds[k], expected[k], 1e-12, 0.0);
}

void bearings_fan_out_in_the_body_frame(void** /*state*/) {
  const ObstacleWorld world({}, kArea);
  const ProximitySensor round(exact(4), 1, world);
  assert_close(round.bearing_rad(0), 0.0, 1e-15, 0.0);
  assert_close(round.bearing_rad(1), kPi / 2, 1e-15, 0.0);
  assert_close(round.bearing_rad(2), kPi, 1e-15, 0.0);
  assert_close(round.bearing_rad(3), -kPi / 2, 1e-15, 0.0);
  const ProximitySensor front(exact(3, 90.0), 1, world);
  assert_close(front.bearing_rad(0), -kPi / 4, 1e-15, 0.0);
  assert_close(front.bearing_rad(1), 0.0, 1e-15, 0.0);
  assert_close(front.bearing_rad(2), kPi / 4, 1e-15, 0.0);
  const ProximitySensor one(exact(1, 30.0), 1, world);
  assert_close(one.bearing_rad(0), 0.0, 0.0, 0.0);
}

void returns_without_noise_are_exact(void** /*state*/) {
  // A unit circle 5 m east, a wall [−1, 1] × [3, 4] north; range 5.
  const ObstacleWorld world({fixed(circle_shape(Vec2(5.0, 0.0), 1.0)),
                             fixed(rectangle_shape(Vec2(-1.0, 3.0), Vec2(1.0, 4.0), 0.0))},
                            kArea);
  ProximitySensor sensor(exact(4), 9, world);
  ProximityScan s = sensor.scan(Pose{0.0, 0.0, 0.0}, 0.0);
  assert_status(dfcov::ctrl::validate(s), Status::ok);
  assert_int_equal(s.agent_id, 9);
  assert_int_equal(s.count, 4);
  assert_close(s.max_range_m, 5.0, 0.0, 0.0);
  assert_true(s.beams[0].returned);
  assert_close(s.beams[0].range_m, 4.0, 1e-12, 0.0);
  assert_true(s.beams[1].returned);
  assert_close(s.beams[1].range_m, 3.0, 1e-12, 0.0);
  assert_false(s.beams[2].returned);
  assert_false(s.beams[3].returned);
  // Facing north, beam 3 (to the right) looks east, beam 0 north.
  s = sensor.scan(Pose{0.0, 0.0, kPi / 2}, 0.1);
  assert_close(s.beams[3].range_m, 4.0, 1e-12, 0.0);
  assert_close(s.beams[0].range_m, 3.0, 1e-12, 0.0);
  assert_false(s.beams[1].returned || s.beams[2].returned);
  // With a 3.5 m range only the wall (3 m) is seen, not the circle (4 m).
  SensorSpec shorter = exact(4);
  shorter.range_m = 3.5;
  ProximitySensor near(shorter, 9, world);
  s = near.scan(Pose{0.0, 0.0, 0.0}, 0.0);
  assert_false(s.beams[0].returned);
  assert_true(s.beams[1].returned);
}

void moving_obstacles_are_seen_where_they_are(void** /*state*/) {
  ObstacleSpec mover = fixed(circle_shape(Vec2(5.0, 0.0), 1.0));
  mover.motion.kind = MotionKind::velocity;
  mover.motion.velocity_mps = Vec2(-0.5, 0.0);
  const ObstacleWorld world({mover}, kArea);
  ProximitySensor sensor(exact(1, 10.0), 1, world);
  assert_close(sensor.scan(Pose{}, 0.0).beams[0].range_m, 4.0, 1e-12, 0.0);
  assert_close(sensor.scan(Pose{}, 2.0).beams[0].range_m, 3.0, 1e-12, 0.0);
}

// With σ = 0.01 m the returns scatter round the true 4 m with that spread; the same seed and
// agent give the same draws, another agent or seed others.
void noise_has_its_spread_and_repeats(void** /*state*/) {
  const ObstacleWorld world({fixed(circle_shape(Vec2(5.0, 0.0), 1.0))}, kArea);
  SensorSpec spec = exact(1, 10.0);
  spec.noise_m = 0.01;
  ProximitySensor a(spec, 4, world);
  ProximitySensor again(spec, 4, world);
  ProximitySensor other_agent(spec, 5, world);
  spec.seed = 2;
  ProximitySensor other_seed(spec, 4, world);
  const int n = 20000;
  double sum = 0.0;
  double sum2 = 0.0;
  int same_as_other_agent = 0;
  int same_as_other_seed = 0;
  for (int k = 0; k < n; ++k) {
    const double t = 0.1 * k;
    const double r = a.scan(Pose{}, t).beams[0].range_m;
    assert_true(r == again.scan(Pose{}, t).beams[0].range_m);
    same_as_other_agent += r == other_agent.scan(Pose{}, t).beams[0].range_m ? 1 : 0;
    same_as_other_seed += r == other_seed.scan(Pose{}, t).beams[0].range_m ? 1 : 0;
    sum += r - 4.0;
    sum2 += (r - 4.0) * (r - 4.0);
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  assert_close(mean, 0.0, 4.0 * 0.01 / std::sqrt(n), 0.0);  // 4 standard errors
  assert_close(sd, 0.01, 0.0, 0.03);                        // ~6 standard errors of the spread
  assert_int_equal(same_as_other_agent, 0);
  assert_int_equal(same_as_other_seed, 0);
}

void noise_never_leaves_the_range(void** /*state*/) {
  const ObstacleWorld world({fixed(circle_shape(Vec2(5.6, 0.0), 1.0))}, kArea);  // surface at 4.6 m
  SensorSpec spec = exact(1, 10.0);
  spec.noise_m = 1.0;
  ProximitySensor sensor(spec, 1, world);
  int clamped_high = 0;
  for (int k = 0; k < 2000; ++k) {
    const ProximityScan s = sensor.scan(Pose{}, 0.1 * k);
    assert_true(s.beams[0].returned);
    assert_true(s.beams[0].range_m >= 0.0 && s.beams[0].range_m <= 5.0);
    clamped_high += s.beams[0].range_m == 5.0 ? 1 : 0;
    assert_status(dfcov::ctrl::validate(s), Status::ok);
  }
  assert_true(clamped_high > 400);  // P(noise > 0.4 σ) ≈ 0.34: the clamp really acts
}

// An agent circling a pillar between two walls, scanning at 10 Hz with σ = 1 cm: every point
// its memory keeps lies within 5σ of a real surface, and the nearest remembered point is the
// nearest surface (2 m off: beam 4 looks straight at the pillar's centre) within 5σ.
void scans_feed_the_obstacle_memory(void** /*state*/) {
  const ObstacleWorld world({fixed(rectangle_shape(Vec2(-6.0, -6.0), Vec2(6.0, -5.0), 0.0)),
                             fixed(rectangle_shape(Vec2(-6.0, 5.0), Vec2(6.0, 6.0), 0.0)),
                             fixed(circle_shape(Vec2(0.0, 0.0), 1.0))},
                            kArea);
  SensorSpec spec;  // 16 beams, 360°, 5 m, 10 Hz, 1 cm
  ProximitySensor sensor(spec, 2, world);
  dfcov::ctrl::ObstacleMemory memory;
  // A long memory, so that the points of the whole circuit accumulate (the default forgets
  // after 1 s, docs/framework.md §13).
  dfcov::ctrl::ObstacleMemoryParams params;
  params.timeout_s = 60.0;
  assert_status(memory.configure(params, GridSpec{-20.0, -20.0, 0.5, 80, 80}), Status::ok);
  int checked = 0;
  for (int step = 0; step < 600; ++step) {
    const double t = 0.05 * step;
    const double a = 0.1 * t;
    const Pose pose{3.0 * std::cos(a), 3.0 * std::sin(a), a + kPi / 2};
    if (!sensor.scan_due(t)) continue;
    assert_status(memory.add_scan(sensor.scan(pose, t)), Status::ok);
    for (const dfcov::ctrl::ObstaclePoint& p : memory.points()) {
      assert_true(std::fabs(world.distance_m(p.position, t)) < 0.05);
    }
    dfcov::FixedVector<Vec2, dfcov::ctrl::kMaxObstaclePoints> near;
    memory.positions_near(pose.position(), 5.0, near);
    double nearest = INFINITY;
    for (const Vec2& p : near) nearest = std::fmin(nearest, (p - pose.position()).norm());
    assert_close(nearest, 2.0, 0.05, 0.0);
    ++checked;
  }
  assert_int_equal(checked, 300);
  assert_true(memory.points().size() > 30);
  assert_true(memory.newly_occupied_cells().size() > 10);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(scans_come_at_the_rate),
      cmocka_unit_test(bearings_fan_out_in_the_body_frame),
      cmocka_unit_test(returns_without_noise_are_exact),
      cmocka_unit_test(moving_obstacles_are_seen_where_they_are),
      cmocka_unit_test(noise_has_its_spread_and_repeats),
      cmocka_unit_test(noise_never_leaves_the_range),
      cmocka_unit_test(scans_feed_the_obstacle_memory),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
