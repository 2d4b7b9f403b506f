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

}  // namespace dfcov::sim
