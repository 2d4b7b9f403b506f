#pragma once
// A raster d* arrives as density_tile_count DensityTiles of 16 × 16 cells (docs/dds.md); this
// puts them into one value per map cell and says when every tile is there. Restricted.
#include <array>
#include <bitset>
#include <cstdint>

#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/estimate/coverage_tile.hpp"

namespace dfcov::agent {

// The most tiles a map of kMaxMapCells can need when its sides are not multiples of 16.
inline constexpr std::size_t kMaxDensityTiles = 1024;

class RasterAssembler {
 public:
  // invalid_argument: the grid's tile count is not `tile_count`; capacity_exceeded: too big.
  Status begin(std::uint32_t mission_id, const GridSpec& grid, std::uint32_t tile_count);
  void reset() { active_ = false; }
  // A tile of the mission begun: values row-major within the tile, row 0 at the bottom. Cells
  // beyond the grid's edge are ignored. out_of_range: tile coordinates outside the grid;
  // not_finite / invalid_argument: a value inside the grid is NaN/inf or negative;
  // unknown_id: another mission's tile.
  Status add(std::uint32_t mission_id, std::int32_t tile_col, std::int32_t tile_row, Span<const float> values);
  bool active() const { return active_; }
  bool complete() const { return active_ && received_ == expected_; }
  std::uint32_t mission_id() const { return mission_id_; }
  Span<const float> values() const { return Span<const float>(values_.data(), grid_.cell_count()); }

 private:
  bool active_ = false;
  std::uint32_t mission_id_ = 0;
  GridSpec grid_{};
  std::int32_t tile_cols_ = 0;
  std::int32_t tile_rows_ = 0;
  std::uint32_t expected_ = 0;
  std::uint32_t received_ = 0;
  std::bitset<kMaxDensityTiles> seen_{};
  std::array<float, ctrl::kMaxMapCells> values_{};
};

}  // namespace dfcov::agent
