#pragma once
// The numbers of a run's obstacles that summary.json reports.
#include <cstdint>
#include <limits>

#include "runner/run_log.hpp"
#include "scenario/scenario.hpp"

namespace dfcov::sim {

struct ObstacleSummary {
  std::size_t count = 0;
  std::size_t moving = 0;
  std::size_t cells = 0;
  std::size_t reachable_cells = 0;  // centres outside every static obstacle
  // Over every step: the closest approach (signed, +inf without obstacles) and the agent-steps
  // closer than r_o; over the logged steps: the most agents closer than r_o at once.
  double min_distance_m = std::numeric_limits<double>::infinity();
  std::int64_t collision_agent_steps = 0;
  std::int32_t max_collisions_at_once = 0;
};

ObstacleSummary summarise_obstacles(const Scenario& scenario, const RunLog& log);

}  // namespace dfcov::sim
