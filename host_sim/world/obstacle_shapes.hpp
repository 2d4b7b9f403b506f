#pragma once
// The shapes of the simulator's obstacles and the three questions the world asks of them: how
// far a point is from the surface, where a sensor beam first meets it, and whether a point is
// inside. Host-side C++; the agents never see any of this, only their sensors' returns.
#include <optional>
#include <vector>

#include "dfcov/common/geometry.hpp"

namespace dfcov::sim {

enum class ShapeKind { circle, polygon };

// A circle, or a simple polygon (a rectangle is stored as its four corners). Either
// orientation of the vertices is fine.
struct ObstacleShape {
  ShapeKind kind = ShapeKind::circle;
  Vec2 centre_m = Vec2::Zero();  // circle
  double radius_m = 0.0;         // circle
  std::vector<Vec2> vertices_m;  // polygon, ≥ 3, simple
};

ObstacleShape circle_shape(const Vec2& centre_m, double radius_m);
ObstacleShape polygon_shape(std::vector<Vec2> vertices_m);
// The box [min, max] turned counter-clockwise about its centre by angle_rad.
ObstacleShape rectangle_shape(const Vec2& min_m, const Vec2& max_m, double angle_rad);

// Signed distance from q to the surface: > 0 outside, < 0 inside, 0 on it.
double signed_distance_m(const ObstacleShape& shape, const Vec2& q);

// Distance along the ray origin + s·direction (direction a unit vector) to the first point of
// the shape, when it is at most max_m; 0 when the origin is inside or on it.
std::optional<double> ray_distance_m(const ObstacleShape& shape, const Vec2& origin,
                                     const Vec2& direction, double max_m);

Box bounding_box(const ObstacleShape& shape);

// The boundary as a closed polyline (a circle by `circle_segments` chords), for pictures.
std::vector<Vec2> outline(const ObstacleShape& shape, int circle_segments = 72);

}  // namespace dfcov::sim
