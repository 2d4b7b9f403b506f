#pragma once
// The motion keys of one [[obstacles]] entry: none (static), velocity_mps = [vx, vy] (a
// straight line, bouncing off the world's boundary), or path_m = [[x, y], ...] with speed_mps
// (round the closed path).
#include <optional>
#include <string_view>
#include <vector>

#include "scenario/diagnostics.hpp"
#include "scenario/origin.hpp"
#include "scenario/table_view.hpp"
#include "world/obstacle_motion.hpp"

namespace dfcov::sim::scenario_read {

const std::vector<std::string_view>& motion_keys();

struct MotionRead {
  std::optional<ObstacleMotion> motion;  // when every key was right
  Origin speed_origin;  // velocity_mps or speed_mps: where a speed problem is reported
};

MotionRead read_obstacle_motion(const TableView& obstacle, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
