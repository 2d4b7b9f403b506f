#include "launcher/mission_plan.hpp"

#include "processes/mission_message.hpp"

namespace dfcov::launcher {

std::vector<PlannedMission> mission_plan(const sim::Scenario& scenario) {
  std::vector<PlannedMission> plan;
  plan.push_back({0.0, scenario.mission, scenario.density_raster});
  for (const sim::RetaskSpec& r : scenario.retasks)
    plan.push_back({r.at_s, sim::retask_mission(scenario, r), r.raster});
  return plan;
}

std::string launch_refusal(const sim::Scenario& scenario) {
  if (scenario.agents.empty()) return {};
  const ctrl::Gains& first = scenario.agents.front().config.gains;
  for (const sim::AgentSpec& spec : scenario.agents) {
    const ctrl::Gains& g = spec.config.gains;
    if (g.coverage != first.coverage || g.collision != first.collision || g.waypoint != first.waypoint) {
      return "agent " + std::to_string(spec.config.id) + "'s gains differ from agent " +
             std::to_string(scenario.agents.front().config.id) + "'s: a Mission carries one set of gains for the team";
    }
  }
  return {};
}

const char* task_kind_name(ctrl::TaskKind kind) {
  switch (kind) {
    case ctrl::TaskKind::uniform:
      return "uniform";
    case ctrl::TaskKind::static_density:
      return "static_density";
    case ctrl::TaskKind::target_assignment:
      return "target_assignment";
    case ctrl::TaskKind::effective:
      return "effective";
    case ctrl::TaskKind::persistent:
      return "persistent";
  }
  return "unknown";
}

}  // namespace dfcov::launcher
