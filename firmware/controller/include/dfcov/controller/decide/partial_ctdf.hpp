#pragma once
// Agent i's partial cTDF (2.26)–(2.27): only the neighbours whose windows overlap the region
// it works on, each prepared once per pass.
#include "dfcov/common/fixed_vector.hpp"
#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/capacity.hpp"

namespace dfcov::ctrl {

// An ADF with the cells its window covers on the map: membership is decided on integer cell
// ranges, exactly as accumulate_adf decides it, so local and global ξ agree cell by cell even
// when a window edge falls on a cell centre.
struct WindowedAdf {
  PreparedAdf adf{};
  CellWindow cells{};

  bool covers(std::int32_t col, std::int32_t row) const {
    return col >= cells.col_begin && col < cells.col_end && row >= cells.row_begin && row < cells.row_end;
  }
  double value_at(std::int32_t col, std::int32_t row, const Vec2& q) const {
    return covers(col, row) ? adf_value(adf, q) : 0.0;
  }
};

WindowedAdf window_on(const GridSpec& grid, const PreparedAdf& adf);

using OverlappingAdfs = FixedVector<WindowedAdf, kMaxNeighbours>;

// Replaces `out` with the neighbours whose windows overlap `region`.
void collect_overlapping(const GridSpec& grid, Span<const PlacedAdf> neighbours, const Box& region,
                         OverlappingAdfs& out);

// How many of the overlapping neighbours' windows hold cell (col, row).
std::int32_t covering_count(const OverlappingAdfs& overlapping, std::int32_t col, std::int32_t row);

// Σ_j d_j at cell (col, row), centre q, over the overlapping neighbours that cover it.
double others_coverage(const OverlappingAdfs& overlapping, std::int32_t col, std::int32_t row, const Vec2& q);

}  // namespace dfcov::ctrl
