// Moving obstacles (host_sim/world/obstacle_motion.hpp): a velocity obstacle bounces off the
// world's boundary like a mirror, a path obstacle goes round its closed path at its speed;
// positions worked out by hand at chosen instants.
#include <cmath>

#include "world/obstacle_motion.hpp"
#include "world/obstacle_shapes.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Box;
using dfcov::Vec2;
using dfcov::sim::bounding_box;
using dfcov::sim::circle_shape;
using dfcov::sim::displacement_at;
using dfcov::sim::loop_length_m;
using dfcov::sim::MotionKind;
using dfcov::sim::ObstacleMotion;
using dfcov::sim::speed_of;

constexpr double kTol = 1e-12;
const Box kWorld{0.0, 0.0, 10.0, 10.0};

void velocity_bounces_off_the_boundary(void** /*state*/) {
  // A unit circle at (5, 5) moving at (2, −1): free in x within ±4, in y within ±4.
  const Box box = bounding_box(circle_shape(Vec2(5.0, 5.0), 1.0));
  ObstacleMotion m;
  m.kind = MotionKind::velocity;
  m.velocity_mps = Vec2(2.0, -1.0);
  assert_close(speed_of(m), std::sqrt(5.0), kTol, 0.0);
  const struct {
    double t_s;
    double dx;
    double dy;
  } expected[] = {{0.0, 0.0, 0.0},  {1.0, 2.0, -1.0}, {2.0, 4.0, -2.0},  // touches x = 10 at t = 2
                  {3.0, 2.0, -3.0}, {4.0, 0.0, -4.0},                     // touches y = 0 at t = 4
                  {5.0, -2.0, -3.0}, {6.0, -4.0, -2.0}, {8.0, 0.0, 0.0},  // x: period 8 s
                  {16.0, 0.0, 0.0}, {17.0, 2.0, -1.0}};
  for (const auto& e : expected) {
    assert_vec_close(displacement_at(m, box, kWorld, e.t_s), Vec2(e.dx, e.dy), kTol, 0.0);
  }
  // A shape filling the world's width cannot move across it.
  const Box wide{0.0, 4.0, 10.0, 6.0};
  assert_vec_close(displacement_at(m, wide, kWorld, 1.0), Vec2(0.0, -1.0), kTol, 0.0);
}

void path_loops_at_its_speed(void** /*state*/) {
  // (0, 0) → (4, 0) → (4, 3) → back to (0, 0): 4 + 3 + 5 = 12 m, at 2 m/s: 6 s a loop.
  ObstacleMotion m;
  m.kind = MotionKind::path;
  m.path_m = {Vec2(0.0, 0.0), Vec2(4.0, 0.0), Vec2(4.0, 3.0)};
  m.speed_mps = 2.0;
  assert_close(loop_length_m(m), 12.0, kTol, 0.0);
  assert_close(speed_of(m), 2.0, 0.0, 0.0);
  const Box any{0.0, 0.0, 1.0, 1.0};  // not used by a path
  const struct {
    double t_s;
    double dx;
    double dy;
  } expected[] = {{0.0, 0.0, 0.0}, {1.0, 2.0, 0.0}, {2.0, 4.0, 0.0}, {2.5, 4.0, 1.0},
                  {4.5, 2.4, 1.8},  // 2 m down the 5 m diagonal from (4, 3)
                  {6.0, 0.0, 0.0}, {7.0, 2.0, 0.0}, {62.5, 4.0, 1.0}};
  for (const auto& e : expected) {
    assert_vec_close(displacement_at(m, any, kWorld, e.t_s), Vec2(e.dx, e.dy), 1e-9, 0.0);
  }
  // The displacement is relative to the first point: a path written elsewhere moves the same.
  ObstacleMotion shifted = m;
  for (Vec2& p : shifted.path_m) p += Vec2(100.0, -7.0);
  assert_vec_close(displacement_at(shifted, any, kWorld, 4.5), Vec2(2.4, 1.8), 1e-9, 0.0);
}

void fixed_never_moves(void** /*state*/) {
  const ObstacleMotion m;
  assert_true(speed_of(m) == 0.0);
  assert_true(displacement_at(m, kWorld, kWorld, 123.0).isZero(0.0));
  assert_true(loop_length_m(m) == 0.0);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(velocity_bounces_off_the_boundary),
      cmocka_unit_test(path_loops_at_its_speed),
      cmocka_unit_test(fixed_never_moves),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
