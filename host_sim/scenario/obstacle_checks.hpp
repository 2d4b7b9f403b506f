#pragma once
// The rules that tie the agents to the obstacles, judged once both are read: no agent starts
// inside an obstacle or within r_o of one, and every agent's sensor sees far and often enough
// for the barrier and the step guard to know an obstacle before it matters.
#include <optional>
#include <vector>

#include "dfcov/controller/decide/obstacle_term.hpp"
#include "scenario/diagnostics.hpp"
#include "scenario/obstacles_section.hpp"
#include "scenario/scenario.hpp"
#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

struct ObstacleCheckContext {
  const std::vector<AgentSpec>* agents = nullptr;  // as read_agents returned them
  const ObstaclesRead* obstacles = nullptr;
  std::optional<ctrl::ObstacleRadii> radii;  // unset when [collision] was wrong
  std::optional<double> period_s;            // unset when [time] was wrong
};

// Nothing to judge without obstacles. Problems already reported elsewhere (a bad start, a bad
// sensor value) are not judged again.
void check_agents_among_obstacles(const TableView& root, const ObstacleCheckContext& context, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
