#include "world/obstacle_motion.hpp"

#include <cmath>

namespace dfcov::sim {

namespace {

// One coordinate of a point moving at `speed` from 0 and reflected at lo ≤ 0 and hi ≥ 0: a
// triangle wave, so the bounce needs no state.
double bounced(double lo, double hi, double speed, double t_s) {
  const double span = hi - lo;
  if (!(span > 0.0)) return 0.0;
  double phase = std::fmod(-lo + speed * t_s, 2.0 * span);
  if (phase < 0.0) phase += 2.0 * span;
  return lo + (phase <= span ? phase : 2.0 * span - phase);
}

Vec2 along_loop(const std::vector<Vec2>& path, double travelled_m) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Vec2& from = path[i];
    const Vec2& to = path[(i + 1) % path.size()];
    const double length = (to - from).norm();
    if (travelled_m <= length && length > 0.0) return from + (travelled_m / length) * (to - from);
    travelled_m -= length;
  }
  return path.front();  // rounding at the very end of the loop
}

}  // namespace

double speed_of(const ObstacleMotion& motion) {
  switch (motion.kind) {
    case MotionKind::fixed: return 0.0;
    case MotionKind::velocity: return motion.velocity_mps.norm();
    case MotionKind::path: return motion.speed_mps;
  }
  return 0.0;
}

double loop_length_m(const ObstacleMotion& motion) {
  if (motion.kind != MotionKind::path) return 0.0;
  double length = 0.0;
  for (std::size_t i = 0; i < motion.path_m.size(); ++i) {
    length += (motion.path_m[(i + 1) % motion.path_m.size()] - motion.path_m[i]).norm();
  }
  return length;
}

Vec2 displacement_at(const ObstacleMotion& motion, const Box& shape_box, const Box& world, double t_s) {
  switch (motion.kind) {
    case MotionKind::fixed: return Vec2::Zero();
    case MotionKind::velocity:
      return Vec2(bounced(world.min_x_m - shape_box.min_x_m, world.max_x_m - shape_box.max_x_m,
                          motion.velocity_mps.x(), t_s),
                  bounced(world.min_y_m - shape_box.min_y_m, world.max_y_m - shape_box.max_y_m,
                          motion.velocity_mps.y(), t_s));
    case MotionKind::path: {
      const double loop = loop_length_m(motion);
      if (!(loop > 0.0)) return Vec2::Zero();
      return along_loop(motion.path_m, std::fmod(motion.speed_mps * t_s, loop)) - motion.path_m.front();
    }
  }
  return Vec2::Zero();
}

}  // namespace dfcov::sim
