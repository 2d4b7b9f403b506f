#pragma once
// How an obstacle moves: it keeps its shape and orientation and is carried along, either in a
// straight line that bounces off the world's boundary or round a closed path. Its position is
// a function of time alone, so any instant can be asked for in any order (sensor, metrics,
// pictures) and a run repeats exactly.
#include <vector>

#include "dfcov/common/geometry.hpp"

namespace dfcov::sim {

enum class MotionKind { fixed, velocity, path };

struct ObstacleMotion {
  MotionKind kind = MotionKind::fixed;
  // velocity: constant velocity; each component reverses where the shape's bounding box meets
  // the world's boundary (a mirror bounce, so the speed never changes).
  Vec2 velocity_mps = Vec2::Zero();
  // path: the shape is displaced by path(t) − path_m[0], path(t) running along path_m[0] →
  // path_m[1] → … → path_m[n−1] → path_m[0] at speed_mps, round and round.
  std::vector<Vec2> path_m;
  double speed_mps = 0.0;
};

// The speed the obstacle moves at (0 when fixed); a bound of its speed at every instant.
double speed_of(const ObstacleMotion& motion);

// Length of the closed path (0 unless kind is path).
double loop_length_m(const ObstacleMotion& motion);

// How far the obstacle is from where the file puts it, at t_s ≥ 0. `shape_box` is its
// bounding box as written, `world` the world's rectangle (used by the bounce only; the box
// must start inside it).
Vec2 displacement_at(const ObstacleMotion& motion, const Box& shape_box, const Box& world, double t_s);

}  // namespace dfcov::sim
