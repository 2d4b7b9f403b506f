#include "dfcov/controller/decide/waypoint_term.hpp"

#include "dfcov/controller/task/task_field.hpp"

namespace dfcov::ctrl {

Vec3 waypoint_gradient(const Pose& pose, const Vec2& waypoint, double gain) {
  const Vec2 offset = pose.position() - waypoint;
  return Vec3(gain * offset.x(), gain * offset.y(), 0.0);
}

bool find_waypoint(const TaskField& task, const Vec2& from, double threshold, Span<const Vec2> claimed,
                   double exclusion_m, Vec2& waypoint) {
  const GridSpec& grid = task.grid();
  const double exclusion2 = exclusion_m * exclusion_m;
  double best2 = -1.0;
  for (std::int32_t row = 0; row < grid.rows; ++row) {
    for (std::int32_t col = 0; col < grid.cols; ++col) {
      const Vec2 q = grid.cell_centre(col, row);
      const double distance2 = (q - from).squaredNorm();
      if (best2 >= 0.0 && distance2 >= best2) continue;
      if (!(task.desired(grid.index(col, row), q) > threshold)) continue;
      bool taken = false;
      for (const Vec2& c : claimed) taken = taken || (q - c).squaredNorm() < exclusion2;
      if (taken) continue;
      best2 = distance2;
      waypoint = q;
    }
  }
  return best2 >= 0.0;
}

}  // namespace dfcov::ctrl
