#pragma once
// One [[obstacles]] entry of a scenario: a shape as written and how it moves.
#include "world/obstacle_motion.hpp"
#include "world/obstacle_shapes.hpp"

namespace dfcov::sim {

struct ObstacleSpec {
  ObstacleShape shape{};  // where it is at t = 0
  ObstacleMotion motion{};

  bool is_static() const { return motion.kind == MotionKind::fixed; }
};

}  // namespace dfcov::sim
