// Obstacle geometry (host_sim/world/obstacle_shapes.hpp, polygon_check.hpp, obstacle_world.hpp):
// signed distances and ray hits of circles, rectangles (turned or not) and a non-convex
// polygon against values worked out by hand, the simplicity check of polygons, and the world's
// nearest surface, nearest hit and reachable cells.
#include <cmath>
#include <optional>
#include <vector>

#include "world/obstacle_world.hpp"
#include "world/polygon_check.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Box;
using dfcov::GridSpec;
using dfcov::kPi;
using dfcov::Vec2;
using dfcov::sim::check_polygon;
using dfcov::sim::circle_shape;
using dfcov::sim::MotionKind;
using dfcov::sim::ObstacleShape;
using dfcov::sim::ObstacleSpec;
using dfcov::sim::ObstacleWorld;
using dfcov::sim::polygon_shape;
using dfcov::sim::PolygonProblem;
using dfcov::sim::ray_distance_m;
using dfcov::sim::rectangle_shape;
using dfcov::sim::signed_distance_m;

constexpr double kTol = 1e-12;

Vec2 unit(double angle_rad) { return Vec2(std::cos(angle_rad), std::sin(angle_rad)); }

// An L: the square [0, 4]² without [1, 4] × [1, 4].
ObstacleShape ell() {
  return polygon_shape({Vec2(0, 0), Vec2(4, 0), Vec2(4, 1), Vec2(1, 1), Vec2(1, 4), Vec2(0, 4)});
}

void assert_hit(const std::optional<double>& hit, double expected) {
  assert_true(hit.has_value());
  assert_close(*hit, expected, kTol, kTol);
}

void circle_distances(void** /*state*/) {
  const ObstacleShape c = circle_shape(Vec2(2.0, 1.0), 1.0);
  assert_close(signed_distance_m(c, Vec2(5.0, 5.0)), 4.0, kTol, 0.0);  // 5 to the centre, less r
  assert_close(signed_distance_m(c, Vec2(3.0, 1.0)), 0.0, kTol, 0.0);
  assert_close(signed_distance_m(c, Vec2(2.0, 1.0)), -1.0, kTol, 0.0);
  assert_close(signed_distance_m(c, Vec2(2.0, 1.25)), -0.75, kTol, 0.0);
}

void rectangle_distances(void** /*state*/) {
  const ObstacleShape r = rectangle_shape(Vec2(0.0, 0.0), Vec2(4.0, 2.0), 0.0);
  assert_close(signed_distance_m(r, Vec2(5.0, 1.0)), 1.0, kTol, 0.0);
  assert_close(signed_distance_m(r, Vec2(2.0, 3.0)), 1.0, kTol, 0.0);
  assert_close(signed_distance_m(r, Vec2(6.0, 5.0)), std::sqrt(13.0), kTol, 0.0);  // to the corner (4, 2)
  assert_close(signed_distance_m(r, Vec2(1.0, 1.0)), -1.0, kTol, 0.0);
  assert_close(signed_distance_m(r, Vec2(3.5, 1.0)), -0.5, kTol, 0.0);
  // Turned a quarter about its centre (2, 1): x in [1, 3], y in [−1, 3].
  const ObstacleShape q = rectangle_shape(Vec2(0.0, 0.0), Vec2(4.0, 2.0), kPi / 2);
  assert_close(signed_distance_m(q, Vec2(5.0, 1.0)), 2.0, kTol, 0.0);
  assert_close(signed_distance_m(q, Vec2(2.0, 5.0)), 2.0, kTol, 0.0);
  assert_close(signed_distance_m(q, Vec2(2.0, -0.5)), -0.5, kTol, 0.0);
  // The square [−1, 1]² turned by 45°: a diamond with corners at distance √2 on the axes.
  const ObstacleShape d = rectangle_shape(Vec2(-1.0, -1.0), Vec2(1.0, 1.0), kPi / 4);
  assert_close(signed_distance_m(d, Vec2(3.0, 0.0)), 3.0 - std::sqrt(2.0), kTol, 0.0);
  assert_close(signed_distance_m(d, Vec2(2.0, 2.0)), 2.0 * std::sqrt(2.0) - 1.0, kTol, 0.0);  // to x + y = √2
  assert_close(signed_distance_m(d, Vec2(0.0, 0.0)), -1.0, kTol, 0.0);
}

void non_convex_polygon_distances(void** /*state*/) {
  const ObstacleShape l = ell();
  assert_close(signed_distance_m(l, Vec2(2.0, 2.0)), 1.0, kTol, 0.0);  // in the notch: outside
  assert_close(signed_distance_m(l, Vec2(3.0, 3.0)), 2.0, kTol, 0.0);   // to (3, 1) on the notch's floor
  assert_close(signed_distance_m(l, Vec2(1.5, 1.2)), 0.2, kTol, 0.0);
  assert_close(signed_distance_m(l, Vec2(0.5, 0.5)), -0.5, kTol, 0.0);
  assert_close(signed_distance_m(l, Vec2(3.0, 0.25)), -0.25, kTol, 0.0);
  assert_close(signed_distance_m(l, Vec2(0.5, 3.0)), -0.5, kTol, 0.0);
  assert_close(signed_distance_m(l, Vec2(-3.0, -4.0)), 5.0, kTol, 0.0);
}

void circle_rays(void** /*state*/) {
  const ObstacleShape c = circle_shape(Vec2(5.0, 0.0), 1.0);
  const Vec2 o(0.0, 0.0);
  assert_hit(ray_distance_m(c, o, unit(0.0), 10.0), 4.0);
  assert_false(ray_distance_m(c, o, unit(0.0), 3.9).has_value());  // beyond the range
  assert_hit(ray_distance_m(c, o, unit(0.0), 4.0), 4.0);
  assert_false(ray_distance_m(c, o, unit(kPi / 2), 10.0).has_value());
  assert_false(ray_distance_m(c, o, unit(kPi), 10.0).has_value());  // behind
  // At 0.1 rad: s = 5 cos 0.1 − √(1 − 25 sin² 0.1), hand-expanded.
  const double expected = 5.0 * std::cos(0.1) - std::sqrt(1.0 - 25.0 * std::sin(0.1) * std::sin(0.1));
  assert_hit(ray_distance_m(c, o, unit(0.1), 10.0), expected);
  assert_false(ray_distance_m(c, o, unit(std::asin(1.0 / 5.0) + 1e-6), 10.0).has_value());  // just misses
  assert_hit(ray_distance_m(c, Vec2(5.5, 0.0), unit(1.0), 10.0), 0.0);  // from inside
}

void polygon_rays(void** /*state*/) {
  const ObstacleShape r = rectangle_shape(Vec2(2.0, -1.0), Vec2(4.0, 1.0), 0.0);
  const Vec2 o(0.0, 0.0);
  assert_hit(ray_distance_m(r, o, unit(0.0), 10.0), 2.0);
  assert_hit(ray_distance_m(r, o, unit(std::atan2(0.5, 2.0)), 10.0), std::sqrt(4.25));  // meets x = 2 at y = 0.5
  assert_false(ray_distance_m(r, o, unit(kPi / 4), 10.0).has_value());  // passes above (2, 2)
  assert_false(ray_distance_m(r, o, unit(0.0), 1.99).has_value());
  assert_hit(ray_distance_m(r, Vec2(3.0, 0.0), unit(2.0), 10.0), 0.0);  // from inside
  // From the L's notch: walls at 1 m to the left and below, open to the right and above.
  const ObstacleShape l = ell();
  assert_hit(ray_distance_m(l, Vec2(2.0, 2.0), unit(kPi), 10.0), 1.0);
  assert_hit(ray_distance_m(l, Vec2(2.0, 2.0), unit(-kPi / 2), 10.0), 1.0);
  assert_false(ray_distance_m(l, Vec2(2.0, 2.0), unit(0.0), 10.0).has_value());
  assert_false(ray_distance_m(l, Vec2(2.0, 2.0), unit(kPi / 2), 10.0).has_value());
  // Into the inner corner (1, 1) at 225°: √2.
  assert_hit(ray_distance_m(l, Vec2(2.0, 2.0), unit(1.25 * kPi), 10.0), std::sqrt(2.0));
  // Along the top edge's line (y = 4) onto the vertex (0, 4): met at the vertex, 1 m off.
  assert_hit(ray_distance_m(l, Vec2(-1.0, 4.0), unit(0.0), 10.0), 1.0);
}

void polygon_simplicity(void** /*state*/) {
  assert_int_equal(check_polygon({Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)}).problem, PolygonProblem::none);
  assert_int_equal(check_polygon(ell().vertices_m).problem, PolygonProblem::none);
  assert_int_equal(check_polygon({Vec2(0, 0), Vec2(1, 0)}).problem, PolygonProblem::too_few_vertices);
  const auto repeated = check_polygon({Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(1, 0)});
  assert_int_equal(repeated.problem, PolygonProblem::repeated_vertex);
  assert_int_equal(repeated.vertex_a, 1);
  assert_int_equal(repeated.vertex_b, 3);
  // A bow tie: edges 0 (0,0)–(2,2) and 2 (2,0)–(0,2) cross at (1, 1).
  const auto bow = check_polygon({Vec2(0, 0), Vec2(2, 2), Vec2(2, 0), Vec2(0, 2)});
  assert_int_equal(bow.problem, PolygonProblem::edges_meet);
  assert_int_equal(bow.vertex_a, 0);
  assert_int_equal(bow.vertex_b, 2);
  // A vertex touching another edge, and a polygon with no area.
  assert_int_equal(check_polygon({Vec2(0, 0), Vec2(4, 0), Vec2(4, 4), Vec2(2, 0), Vec2(0, 4)}).problem,
                   PolygonProblem::edges_meet);
  assert_int_equal(check_polygon({Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)}).problem, PolygonProblem::edges_meet);
}

ObstacleSpec fixed(ObstacleShape shape) {
  ObstacleSpec s;
  s.shape = std::move(shape);
  return s;
}

void world_nearest_surface_and_hit(void** /*state*/) {
  const Box area{0.0, 0.0, 20.0, 20.0};
  ObstacleSpec mover = fixed(circle_shape(Vec2(10.0, 10.0), 1.0));
  mover.motion.kind = MotionKind::velocity;
  mover.motion.velocity_mps = Vec2(1.0, 0.0);
  const ObstacleWorld world({fixed(circle_shape(Vec2(5.0, 0.0), 1.0)),
                             fixed(rectangle_shape(Vec2(2.0, 3.0), Vec2(4.0, 6.0), 0.0)), mover},
                            area);
  assert_close(world.distance_m(Vec2(0.0, 0.0), 0.0), 3.6055512754639891, 1e-12, 0.0);  // √13 to (2, 3)
  assert_close(world.distance_m(Vec2(5.0, 2.0), 0.0), 1.0, kTol, 0.0);
  assert_close(world.distance_m(Vec2(3.0, 4.0), 0.0), -1.0, kTol, 0.0);
  // The mover, at x = 12 at t = 2: 2 m short of (15, 10) once its radius is taken off.
  assert_close(world.distance_m(Vec2(15.0, 10.0), 2.0), 2.0, kTol, 0.0);
  assert_close(world.distance_m(Vec2(15.0, 10.0), 0.0), 4.0, kTol, 0.0);
  // Along +x from (0, 0) the circle comes first (4 m); along +y the rectangle is not in the way.
  assert_hit(world.ray_m(Vec2(0.0, 0.0), 0.0, 10.0, 0.0), 4.0);
  assert_false(world.ray_m(Vec2(0.0, 0.0), kPi / 2, 10.0, 0.0).has_value());
  assert_hit(world.ray_m(Vec2(0.0, 4.0), 0.0, 10.0, 0.0), 2.0);
  assert_hit(world.ray_m(Vec2(15.0, 10.0), kPi, 10.0, 2.0), 2.0);  // the mover, where it is at t = 2
  assert_hit(world.ray_m(Vec2(15.0, 10.0), kPi, 10.0, 0.0), 4.0);
  assert_true(world.shape_at(2, 2.0).centre_m.isApprox(Vec2(12.0, 10.0)));

  const auto c = world.clearance({Vec2(0.0, 0.0), Vec2(5.0, 1.3), Vec2(3.0, 4.0)}, 0.0, 0.5);
  assert_close(c.min_distance_m, -1.0, kTol, 0.0);
  assert_int_equal(c.collisions, 2);  // 0.3 m from the circle, and inside the rectangle
  const ObstacleWorld none({}, area);
  assert_true(std::isinf(none.distance_m(Vec2(1.0, 1.0), 0.0)));
  assert_false(none.ray_m(Vec2(1.0, 1.0), 0.0, 5.0, 0.0).has_value());
}

void reachable_cells_leave_out_static_obstacles_only(void** /*state*/) {
  const GridSpec grid{0.0, 0.0, 1.0, 10, 10};
  ObstacleSpec mover = fixed(circle_shape(Vec2(8.0, 8.0), 1.0));
  mover.motion.kind = MotionKind::velocity;
  mover.motion.velocity_mps = Vec2(0.0, -0.5);
  const ObstacleWorld world({fixed(rectangle_shape(Vec2(2.0, 3.0), Vec2(4.0, 6.0), 0.0)), mover},
                            grid.bounds());
  const std::vector<bool> reachable = world.reachable_cells(grid);
  std::size_t blocked = 0;
  for (bool r : reachable) blocked += r ? 0 : 1;
  // Centres (2.5, 3.5), … (3.5, 5.5): 2 columns × 3 rows.
  assert_int_equal(blocked, 6);
  for (int col = 2; col <= 3; ++col) {
    for (int row = 3; row <= 5; ++row) assert_false(reachable[grid.index(col, row)]);
  }
  assert_true(reachable[grid.index(1, 3)]);
  assert_true(reachable[grid.index(4, 5)]);
  assert_true(reachable[grid.index(8, 8)]);  // under the mover, which only passes through
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(circle_distances),
      cmocka_unit_test(rectangle_distances),
      cmocka_unit_test(non_convex_polygon_distances),
      cmocka_unit_test(circle_rays),
      cmocka_unit_test(polygon_rays),
      cmocka_unit_test(polygon_simplicity),
      cmocka_unit_test(world_nearest_surface_and_hit),
      cmocka_unit_test(reachable_cells_leave_out_static_obstacles_only),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
