#include "dfcov/agent/raster_assembler.hpp"

#include <cmath>

namespace dfcov::agent {

Status RasterAssembler::begin(std::uint32_t mission_id, const GridSpec& grid, std::uint32_t tile_count) {
  active_ = false;
  const Status s = grid.validate(ctrl::kMaxMapCells);
  if (!is_ok(s)) return s;
  const std::int32_t cols = (grid.cols + ctrl::kTileSideCells - 1) / ctrl::kTileSideCells;
  const std::int32_t rows = (grid.rows + ctrl::kTileSideCells - 1) / ctrl::kTileSideCells;
  const auto needed = static_cast<std::uint32_t>(cols) * static_cast<std::uint32_t>(rows);
  if (needed > kMaxDensityTiles) return Status::capacity_exceeded;
  if (needed != tile_count) return Status::invalid_argument;
  mission_id_ = mission_id;
  grid_ = grid;
  tile_cols_ = cols;
  tile_rows_ = rows;
  expected_ = needed;
  received_ = 0;
  seen_.reset();
  for (std::size_t i = 0; i < grid.cell_count(); ++i) values_[i] = 0.0f;
  active_ = true;
  return Status::ok;
}

Status RasterAssembler::add(std::uint32_t mission_id, std::int32_t tile_col, std::int32_t tile_row,
                            Span<const float> values) {
  if (!active_ || mission_id != mission_id_) return Status::unknown_id;
  if (tile_col < 0 || tile_row < 0 || tile_col >= tile_cols_ || tile_row >= tile_rows_) return Status::out_of_range;
  if (values.size() != static_cast<std::size_t>(ctrl::kTileCells)) return Status::invalid_argument;
  const std::int32_t col0 = tile_col * ctrl::kTileSideCells;
  const std::int32_t row0 = tile_row * ctrl::kTileSideCells;
  // Check first, so a bad tile leaves the raster as it was.
  for (std::int32_t r = 0; r < ctrl::kTileSideCells && row0 + r < grid_.rows; ++r) {
    for (std::int32_t c = 0; c < ctrl::kTileSideCells && col0 + c < grid_.cols; ++c) {
      const float v = values[static_cast<std::size_t>(r * ctrl::kTileSideCells + c)];
      if (!std::isfinite(v)) return Status::not_finite;
      if (v < 0.0f) return Status::invalid_argument;
    }
  }
  for (std::int32_t r = 0; r < ctrl::kTileSideCells && row0 + r < grid_.rows; ++r) {
    for (std::int32_t c = 0; c < ctrl::kTileSideCells && col0 + c < grid_.cols; ++c) {
      values_[grid_.index(col0 + c, row0 + r)] = values[static_cast<std::size_t>(r * ctrl::kTileSideCells + c)];
    }
  }
  const auto index = static_cast<std::size_t>(tile_row * tile_cols_ + tile_col);
  if (!seen_[index]) {
    seen_[index] = true;
    ++received_;
  }
  return Status::ok;
}

}  // namespace dfcov::agent
