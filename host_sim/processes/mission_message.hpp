#pragma once
// The Mission a run publishes (idl/dfcov.idl): task, cost, gains and grid; a raster density
// goes as 16 × 16 DensityTiles, row-major, row 0 at the bottom, zero beyond the map.
#include <cstdint>
#include <vector>

#include "dfcov.h"
#include "scenario/scenario.hpp"

namespace dfcov::sim {

inline constexpr std::int32_t kDensityTileSide = 16;

// Gains are per agent in the controller but one per mission on the wire: the first agent's.
dfcov_msg_Mission mission_message(std::uint32_t mission_id, const ctrl::Mission& mission,
                                  const ctrl::Gains& gains, const GridSpec& grid, bool raster_density);

std::vector<dfcov_msg_DensityTile> density_tiles(std::uint32_t mission_id, const GridSpec& grid,
                                                 const std::vector<float>& raster);

// One mission of a scenario as it goes out: the tiles (publish them first, so an agent that has
// the Mission finds its raster complete) and the Mission. Tiles only when the task's density is
// a raster and one is given; the gains are the team's (the first agent's: process_mode_refusal
// refuses a team whose gains differ). dfsim's process runner and dflaunch both send these.
struct MissionMessages {
  std::vector<dfcov_msg_DensityTile> tiles;
  dfcov_msg_Mission mission{};
};
MissionMessages mission_messages(std::uint32_t mission_id, const Scenario& scenario, const ctrl::Mission& mission,
                                 const std::vector<float>& raster);

// The mission a [[retask]] switches to: its task with the scenario's cost.
ctrl::Mission retask_mission(const Scenario& scenario, const RetaskSpec& retask);

}  // namespace dfcov::sim
