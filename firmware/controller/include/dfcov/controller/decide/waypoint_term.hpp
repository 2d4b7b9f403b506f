#pragma once
// Waypoint guidance (docs/framework.md §7, (2.20)–(2.21), (2.28)): e_w = ½‖q − w‖², so the pose
// gradient is α(q − w); and the choice of w, the closest uncovered cell that no neighbour has
// claimed.
#include <cstdint>

#include "dfcov/common/geometry.hpp"
#include "dfcov/common/span.hpp"

namespace dfcov::ctrl {

class TaskField;

// What an agent tells its neighbours about its waypoint, so that U* stays consistent.
struct WaypointClaim {
  std::uint16_t source_id = 0;
  double time_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  bool active = false;  // false: the agent holds no waypoint (any earlier claim is released)
};

Vec3 waypoint_gradient(const Pose& pose, const Vec2& waypoint, double gain);

// The centre of the closest cell with d* > threshold, at least exclusion_m from every claimed
// point. False when U* is empty. One pass over the whole map: the straightforward statement of
// (2.28); the controller uses WaypointSearch (waypoint_search.hpp), which finds a cell as near
// without visiting blocks it knows are covered.
bool find_waypoint(const TaskField& task, const Vec2& from, double threshold, Span<const Vec2> claimed,
                   double exclusion_m, Vec2& waypoint);

}  // namespace dfcov::ctrl
