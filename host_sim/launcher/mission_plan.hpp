#pragma once
// What dflaunch sends, and when: the scenario's mission at time 0, then each [[retask]] at its
// at_s (scenario seconds, which dflaunch counts on the wall clock from its first publish). The
// messages themselves come from processes/mission_message.hpp, dfsim's own.
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace dfcov::launcher {

struct PlannedMission {
  double at_s = 0.0;
  ctrl::Mission mission{};
  std::vector<float> raster;  // the density raster, when the task's density is one
};

// In time order (the loader keeps retasks in time order).
std::vector<PlannedMission> mission_plan(const sim::Scenario& scenario);

// Why the scenario's team cannot be sent one Mission (its agents' gains differ: the Mission
// carries one set), or empty.
std::string launch_refusal(const sim::Scenario& scenario);

// "uniform", "static_density", "target_assignment", "effective", "persistent".
const char* task_kind_name(ctrl::TaskKind kind);

}  // namespace dfcov::launcher
