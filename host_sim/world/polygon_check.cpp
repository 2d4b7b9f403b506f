#include "world/polygon_check.hpp"

#include <algorithm>
#include <cmath>

namespace dfcov::sim {

namespace {

// Sign of the turn a → b → c: exact for the inputs' doubles up to one rounding, which is all
// a file's few-digit coordinates need.
int orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double turn = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
  return (turn > 0.0) - (turn < 0.0);
}

// c lies on the segment a–b, given that the three are collinear.
bool within(const Vec2& a, const Vec2& b, const Vec2& c) {
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= c.y() && c.y() <= std::max(a.y(), b.y());
}

// Closed segments p1–p2 and q1–q2 have a point in common.
bool segments_meet(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2) {
  const int o1 = orientation(p1, p2, q1);
  const int o2 = orientation(p1, p2, q2);
  const int o3 = orientation(q1, q2, p1);
  const int o4 = orientation(q1, q2, p2);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && within(p1, p2, q1)) || (o2 == 0 && within(p1, p2, q2)) ||
         (o3 == 0 && within(q1, q2, p1)) || (o4 == 0 && within(q1, q2, p2));
}

}  // namespace

PolygonCheck check_polygon(const std::vector<Vec2>& v) {
  const std::size_t n = v.size();
  if (n < 3) return {PolygonProblem::too_few_vertices, 0, 0};
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      if (v[a] == v[b]) return {PolygonProblem::repeated_vertex, a, b};
    }
  }
  for (std::size_t a = 0; a < n; ++a) {
    const Vec2& a1 = v[a];
    const Vec2& a2 = v[(a + 1) % n];
    for (std::size_t b = a + 1; b < n; ++b) {
      const Vec2& b1 = v[b];
      const Vec2& b2 = v[(b + 1) % n];
      const bool next = b == a + 1;
      const bool wraps = a == 0 && b == n - 1;
      if (next || wraps) {
        // Neighbouring edges share one vertex; they must not also run back along each other.
        const Vec2& shared = next ? a2 : a1;
        const Vec2& from = next ? a1 : a2;
        const Vec2& to = next ? b2 : b1;
        if (orientation(from, shared, to) == 0 && (shared - from).dot(to - shared) < 0.0) {
          return {PolygonProblem::edges_meet, a, b};
        }
        continue;
      }
      if (segments_meet(a1, a2, b1, b2)) return {PolygonProblem::edges_meet, a, b};
    }
  }
  return {};
}

}  // namespace dfcov::sim
