#pragma once
// [[obstacles]] and [obstacles_defaults]: the world's obstacles, and the speed bound every
// agent is told about them.
#include <optional>
#include <vector>

#include "dfcov/common/grid.hpp"
#include "scenario/diagnostics.hpp"
#include "scenario/table_view.hpp"
#include "world/obstacle_spec.hpp"

namespace dfcov::sim::scenario_read {

struct ObstaclesRead {
  std::vector<ObstacleSpec> obstacles;  // those read without a problem, in file order
  std::vector<std::size_t> indices;     // each one's index in [[obstacles]]
  std::vector<int> lines;               // and the line of its table, for messages
  double speed_bound_mps = 0.0;         // obstacles_defaults.speed_bound_mps, or the fastest speed
  bool ok = true;                       // nothing was reported
};

// The grid, when known, is the world the velocity obstacles bounce in.
ObstaclesRead read_obstacles(const TableView& root, const std::optional<GridSpec>& grid, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
