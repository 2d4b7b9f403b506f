#pragma once
// dfcov_msg_Mission → what AgentController needs: ctrl::Mission (TaskSpec + CostParams), the
// gains and the grid. Field meanings mirror the scenario file (host_sim/scenario) exactly:
// task_kind/density_source/error_kind are the octets of TaskKind/DensitySource/ErrorKind,
// targets[0, target_count), a raster density arrives as density_tile_count DensityTiles.
#include <cstdint>

#include "dfcov.h"
#include "dfcov/common/grid.hpp"
#include "dfcov/controller/agent_controller.hpp"

namespace dfcov::agent {

struct DecodedMission {
  std::uint32_t mission_id = 0;
  ctrl::Mission mission{};
  ctrl::Gains gains{};
  GridSpec grid{};
  bool raster = false;  // the density comes as DensityTiles
  std::uint32_t density_tile_count = 0;
};

// not_finite, invalid_argument (an unknown enum octet, bad gains, a raster without tiles),
// capacity_exceeded (targets, map), or what ctrl::validate says of the task and the cost.
Status decode_mission(const dfcov_msg_Mission& m, DecodedMission& out);

}  // namespace dfcov::agent
