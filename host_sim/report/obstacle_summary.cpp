#include "report/obstacle_summary.hpp"

#include <algorithm>

#include "world/obstacle_world.hpp"

namespace dfcov::sim {

ObstacleSummary summarise_obstacles(const Scenario& scenario, const RunLog& log) {
  ObstacleSummary s;
  s.count = scenario.obstacles.size();
  s.moving = static_cast<std::size_t>(std::count_if(scenario.obstacles.begin(), scenario.obstacles.end(),
                                                    [](const ObstacleSpec& o) { return !o.is_static(); }));
  const std::vector<bool> reachable =
      ObstacleWorld(scenario.obstacles, scenario.grid.bounds()).reachable_cells(scenario.grid);
  s.cells = reachable.size();
  s.reachable_cells = static_cast<std::size_t>(std::count(reachable.begin(), reachable.end(), true));
  s.min_distance_m = log.min_obstacle_distance_m;
  s.collision_agent_steps = log.obstacle_collision_agent_steps;
  for (const MetricsRow& row : log.metrics) {
    s.max_collisions_at_once = std::max(s.max_collisions_at_once, row.truth.obstacle_collisions);
  }
  return s;
}

}  // namespace dfcov::sim
