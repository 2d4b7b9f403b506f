#pragma once
// Whether a list of vertices is a simple polygon, the only kind the obstacle geometry handles
// (inside/outside and the ray test assume edges meet only at shared vertices).
#include <cstddef>
#include <vector>

#include "dfcov/common/geometry.hpp"

namespace dfcov::sim {

enum class PolygonProblem {
  none,
  too_few_vertices,   // fewer than 3
  repeated_vertex,    // two vertices at the same place (vertex_a, vertex_b)
  // Edges (vertex_a, vertex_a + 1) and (vertex_b, vertex_b + 1) meet other than at a shared
  // vertex, or run back along each other (so vertices all on one line end up here too).
  edges_meet,
};

struct PolygonCheck {
  PolygonProblem problem = PolygonProblem::none;
  std::size_t vertex_a = 0;
  std::size_t vertex_b = 0;
};

PolygonCheck check_polygon(const std::vector<Vec2>& vertices);

}  // namespace dfcov::sim
