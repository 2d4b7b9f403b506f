#include "world/obstacle_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dfcov::sim {

namespace {

constexpr double kVertexSlack = 1e-12;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double segment_distance_m(const Vec2& q, const Vec2& a, const Vec2& b) {
  const Vec2 edge = b - a;
  const double length2 = edge.squaredNorm();
  const double s = length2 > 0.0 ? std::clamp((q - a).dot(edge) / length2, 0.0, 1.0) : 0.0;
  return (q - (a + s * edge)).norm();
}

// Crossing number with half-open edges, so a ray through a vertex counts once.
bool inside_polygon(const std::vector<Vec2>& v, const Vec2& q) {
  bool inside = false;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    const Vec2& a = v[i];
    const Vec2& b = v[j];
    if ((a.y() > q.y()) != (b.y() > q.y())) {
      const double x_at = a.x() + (q.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (q.x() < x_at) inside = !inside;
    }
  }
  return inside;
}

double polygon_signed_distance_m(const std::vector<Vec2>& v, const Vec2& q) {
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    nearest = std::min(nearest, segment_distance_m(q, v[j], v[i]));
  }
  return inside_polygon(v, q) ? -nearest : nearest;
}

std::optional<double> circle_ray_m(const ObstacleShape& c, const Vec2& origin, const Vec2& direction,
                                   double max_m) {
  const Vec2 m = origin - c.centre_m;
  const double gap = m.squaredNorm() - c.radius_m * c.radius_m;
  if (gap <= 0.0) return 0.0;
  const double b = m.dot(direction);
  const double discriminant = b * b - gap;
  if (discriminant < 0.0 || b > 0.0) return std::nullopt;  // misses, or lies behind
  const double s = -b - std::sqrt(discriminant);
  if (s > max_m) return std::nullopt;
  return std::max(0.0, s);
}

std::optional<double> polygon_ray_m(const std::vector<Vec2>& v, const Vec2& origin, const Vec2& direction,
                                    double max_m) {
  if (polygon_signed_distance_m(v, origin) <= 0.0) return 0.0;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    const Vec2 edge = v[i] - v[j];
    const double denominator = cross(direction, edge);
    // An edge parallel to the ray is met, if at all, at an end it shares with an edge that
    // is not parallel (a simple polygon has area), which finds it.
    if (denominator == 0.0) continue;
    const Vec2 to_start = v[j] - origin;
    const double s = cross(to_start, edge) / denominator;       // along the ray
    const double along_edge = cross(to_start, direction) / denominator;  // along the edge
    // The slack keeps a beam aimed exactly at a vertex from slipping between its two edges
    // by a rounding; it can only add hits within 1e-12 of an edge's length of the edge.
    if (s >= 0.0 && along_edge >= -kVertexSlack && along_edge <= 1.0 + kVertexSlack) {
      nearest = std::min(nearest, s);
    }
  }
  if (nearest > max_m) return std::nullopt;
  return nearest;
}

}  // namespace

ObstacleShape circle_shape(const Vec2& centre_m, double radius_m) {
  ObstacleShape s;
  s.kind = ShapeKind::circle;
  s.centre_m = centre_m;
  s.radius_m = radius_m;
  return s;
}

ObstacleShape polygon_shape(std::vector<Vec2> vertices_m) {
  ObstacleShape s;
  s.kind = ShapeKind::polygon;
  s.vertices_m = std::move(vertices_m);
  return s;
}

ObstacleShape rectangle_shape(const Vec2& min_m, const Vec2& max_m, double angle_rad) {
  const Vec2 centre = 0.5 * (min_m + max_m);
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  std::vector<Vec2> corners;
  for (const Vec2& corner : {min_m, Vec2(max_m.x(), min_m.y()), max_m, Vec2(min_m.x(), max_m.y())}) {
    const Vec2 d = corner - centre;
    corners.push_back(centre + Vec2(c * d.x() - s * d.y(), s * d.x() + c * d.y()));
  }
  return polygon_shape(std::move(corners));
}

double signed_distance_m(const ObstacleShape& shape, const Vec2& q) {
  if (shape.kind == ShapeKind::circle) return (q - shape.centre_m).norm() - shape.radius_m;
  return polygon_signed_distance_m(shape.vertices_m, q);
}

std::optional<double> ray_distance_m(const ObstacleShape& shape, const Vec2& origin,
                                     const Vec2& direction, double max_m) {
  if (shape.kind == ShapeKind::circle) return circle_ray_m(shape, origin, direction, max_m);
  return polygon_ray_m(shape.vertices_m, origin, direction, max_m);
}

Box bounding_box(const ObstacleShape& shape) {
  if (shape.kind == ShapeKind::circle) {
    return Box{shape.centre_m.x() - shape.radius_m, shape.centre_m.y() - shape.radius_m,
               shape.centre_m.x() + shape.radius_m, shape.centre_m.y() + shape.radius_m};
  }
  const double inf = std::numeric_limits<double>::infinity();
  Box box{inf, inf, -inf, -inf};
  for (const Vec2& p : shape.vertices_m) {
    box.min_x_m = std::min(box.min_x_m, p.x());
    box.min_y_m = std::min(box.min_y_m, p.y());
    box.max_x_m = std::max(box.max_x_m, p.x());
    box.max_y_m = std::max(box.max_y_m, p.y());
  }
  return box;
}

std::vector<Vec2> outline(const ObstacleShape& shape, int circle_segments) {
  if (shape.kind == ShapeKind::polygon) return shape.vertices_m;
  std::vector<Vec2> points;
  for (int k = 0; k < circle_segments; ++k) {
    const double a = 2.0 * kPi * k / circle_segments;
    points.push_back(shape.centre_m + shape.radius_m * Vec2(std::cos(a), std::sin(a)));
  }
  return points;
}

}  // namespace dfcov::sim
