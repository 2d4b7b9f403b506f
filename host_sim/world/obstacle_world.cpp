#include "world/obstacle_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dfcov::sim {

ObstacleWorld::ObstacleWorld(std::vector<ObstacleSpec> obstacles, const Box& world)
    : obstacles_(std::move(obstacles)), world_(world) {
  for (const ObstacleSpec& o : obstacles_) boxes_.push_back(bounding_box(o.shape));
}

Vec2 ObstacleWorld::displacement(std::size_t i, double t_s) const {
  return displacement_at(obstacles_[i].motion, boxes_[i], world_, t_s);
}

ObstacleShape ObstacleWorld::shape_at(std::size_t i, double t_s) const {
  ObstacleShape shape = obstacles_[i].shape;
  const Vec2 d = displacement(i, t_s);
  shape.centre_m += d;
  for (Vec2& v : shape.vertices_m) v += d;
  return shape;
}

// A moving shape is asked about the point moved back by its displacement instead of being
// moved itself: the same answer, without copying its vertices.
double ObstacleWorld::distance_m(const Vec2& q, double t_s) const {
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    nearest = std::min(nearest, signed_distance_m(obstacles_[i].shape, q - displacement(i, t_s)));
  }
  return nearest;
}

std::optional<double> ObstacleWorld::ray_m(const Vec2& origin, double angle_rad, double max_m,
                                           double t_s) const {
  const Vec2 direction(std::cos(angle_rad), std::sin(angle_rad));
  std::optional<double> nearest;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const std::optional<double> hit =
        ray_distance_m(obstacles_[i].shape, origin - displacement(i, t_s), direction, max_m);
    if (hit && (!nearest || *hit < *nearest)) nearest = hit;
  }
  return nearest;
}

ObstacleClearance ObstacleWorld::clearance(const std::vector<Vec2>& bodies, double t_s, double safety_m) const {
  ObstacleClearance c;
  c.min_distance_m = std::numeric_limits<double>::infinity();
  for (const Vec2& body : bodies) {
    const double d = distance_m(body, t_s);
    c.min_distance_m = std::min(c.min_distance_m, d);
    if (d < safety_m) ++c.collisions;
  }
  return c;
}

bool ObstacleWorld::inside_static(const Vec2& q) const {
  return std::any_of(obstacles_.begin(), obstacles_.end(), [&](const ObstacleSpec& o) {
    return o.is_static() && signed_distance_m(o.shape, q) < 0.0;
  });
}

std::vector<bool> ObstacleWorld::reachable_cells(const GridSpec& grid) const {
  std::vector<bool> reachable(grid.cell_count(), true);
  for (std::int32_t row = 0; row < grid.rows; ++row) {
    for (std::int32_t col = 0; col < grid.cols; ++col) {
      reachable[grid.index(col, row)] = !inside_static(grid.cell_centre(col, row));
    }
  }
  return reachable;
}

}  // namespace dfcov::sim
