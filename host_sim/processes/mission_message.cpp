#include "processes/mission_message.hpp"

#include <algorithm>

#include "dfcov/agent/conversions.hpp"

namespace dfcov::sim {

namespace {

std::int32_t tiles_along(std::int32_t cells) { return (cells + kDensityTileSide - 1) / kDensityTileSide; }

}  // namespace

dfcov_msg_Mission mission_message(std::uint32_t mission_id, const ctrl::Mission& mission,
                                  const ctrl::Gains& gains, const GridSpec& grid, bool raster_density) {
  dfcov_msg_Mission m{};
  const ctrl::TaskSpec& t = mission.task;
  m.mission_id = mission_id;
  m.task_kind = static_cast<std::uint8_t>(t.kind);
  m.uniform_level = t.uniform_level;
  m.density_source = static_cast<std::uint8_t>(t.density_source);
  m.sinusoid_amplitude = t.sinusoid.amplitude;
  m.sinusoid_wavenumber_per_m = t.sinusoid.wavenumber_per_m;
  m.sinusoid_offset = t.sinusoid.offset;
  const std::size_t targets = std::min<std::size_t>(t.targets.size(), dfcov_msg_kMaxTargets);
  m.target_count = static_cast<std::uint8_t>(targets);
  for (std::size_t i = 0; i < targets; ++i) {
    m.targets[i].x_m = t.targets[i].x_m;
    m.targets[i].y_m = t.targets[i].y_m;
    m.targets[i].descriptor = agent::to_msg(t.targets[i].descriptor);
  }
  m.required_coverage = t.required_coverage;
  m.decay_rate_per_s = t.decay_rate_per_s;
  m.error_kind = static_cast<std::uint8_t>(mission.cost.error_kind);
  m.relative_offset = mission.cost.relative_offset;
  m.penalty_exponent = mission.cost.penalty_exponent;
  m.gain_coverage = gains.coverage;
  m.gain_collision = gains.collision;
  m.gain_waypoint = gains.waypoint;
  m.origin_x_m = grid.origin_x_m;
  m.origin_y_m = grid.origin_y_m;
  m.cell_m = grid.cell_m;
  m.cols = grid.cols;
  m.rows = grid.rows;
  m.density_tile_count =
      raster_density ? static_cast<std::uint32_t>(tiles_along(grid.cols) * tiles_along(grid.rows)) : 0U;
  return m;
}

std::vector<dfcov_msg_DensityTile> density_tiles(std::uint32_t mission_id, const GridSpec& grid,
                                                 const std::vector<float>& raster) {
  std::vector<dfcov_msg_DensityTile> tiles;
  if (raster.size() != grid.cell_count()) return tiles;
  for (std::int32_t tr = 0; tr < tiles_along(grid.rows); ++tr) {
    for (std::int32_t tc = 0; tc < tiles_along(grid.cols); ++tc) {
      dfcov_msg_DensityTile tile{};
      tile.mission_id = mission_id;
      tile.tile_col = tc;
      tile.tile_row = tr;
      for (std::int32_t r = 0; r < kDensityTileSide; ++r) {
        for (std::int32_t c = 0; c < kDensityTileSide; ++c) {
          const std::int32_t col = tc * kDensityTileSide + c;
          const std::int32_t row = tr * kDensityTileSide + r;
          if (col >= grid.cols || row >= grid.rows) continue;
          tile.values[r * kDensityTileSide + c] =
              raster[static_cast<std::size_t>(row) * static_cast<std::size_t>(grid.cols) + static_cast<std::size_t>(col)];
        }
      }
      tiles.push_back(tile);
    }
  }
  return tiles;
}

MissionMessages mission_messages(std::uint32_t mission_id, const Scenario& scenario, const ctrl::Mission& mission,
                                 const std::vector<float>& raster) {
  MissionMessages out;
  const bool with_raster = mission.task.density_source == ctrl::DensitySource::raster && !raster.empty();
  const ctrl::Gains gains = scenario.agents.empty() ? ctrl::Gains{} : scenario.agents.front().config.gains;
  if (with_raster) out.tiles = density_tiles(mission_id, scenario.grid, raster);
  out.mission = mission_message(mission_id, mission, gains, scenario.grid, with_raster);
  return out;
}

ctrl::Mission retask_mission(const Scenario& scenario, const RetaskSpec& retask) {
  return {retask.task, scenario.mission.cost};
}

}  // namespace dfcov::sim
