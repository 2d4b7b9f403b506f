#pragma once
// The [obstacles] table of the agent file (docs/processes.md): every number of
// ctrl::ObstacleParams, its key, its bound and what it means, in one table that the agent file's
// reader and dfsim's writer both walk. Nothing else spells these keys. The controller's
// validate() stays the final word (it also ties keys together: R_o > r_o, the erase width).
#include "dfcov/controller/agent_controller.hpp"

namespace dfcov::agent {

struct ObstacleField {
  const char* key;
  double& (*value)(ctrl::ObstacleParams&);
  bool min_open;  // true: the value must be > 0; false: ≥ 0
  const char* doc;
};

inline constexpr ObstacleField kObstacleFields[] = {
    {"safety_m", [](ctrl::ObstacleParams& p) -> double& { return p.radii.safety_m; }, true,
     "r_o: no agent may come this close to a sensed obstacle point"},
    {"detection_m", [](ctrl::ObstacleParams& p) -> double& { return p.radii.detection_m; }, true,
     "R_o > r_o: the obstacle barrier acts inside it"},
    {"gain", [](ctrl::ObstacleParams& p) -> double& { return p.gain; }, false,
     "γ_o, the weight of the obstacle barrier"},
    {"speed_bound_mps", [](ctrl::ObstacleParams& p) -> double& { return p.speed_bound_mps; }, false,
     "no obstacle moves faster: what the step guard assumes of a point since it was seen"},
    {"resolution_m", [](ctrl::ObstacleParams& p) -> double& { return p.memory.resolution_m; }, true,
     "returns closer than this to a remembered point refresh it"},
    {"erase_width_m", [](ctrl::ObstacleParams& p) -> double& { return p.memory.erase_width_m; }, false,
     "a beam clears remembered points within this of its line, <= resolution_m/2"},
    {"timeout_s", [](ctrl::ObstacleParams& p) -> double& { return p.memory.timeout_s; }, true,
     "a point not seen again for this long is forgotten"},
    {"static_after_s", [](ctrl::ObstacleParams& p) -> double& { return p.memory.static_after_s; }, false,
     "a point settled this long marks its cell occupied (σ = 0)"},
};

// The field's value in `params` (read-only callers: the writer).
inline double value_of(const ObstacleField& field, ctrl::ObstacleParams params) { return field.value(params); }

}  // namespace dfcov::agent
