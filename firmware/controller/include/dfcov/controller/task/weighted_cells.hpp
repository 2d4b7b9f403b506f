#pragma once
// The one loop every pass over the map shares: the cells of a window whose weight σ(q) is not 0
// (σ = 0 marks cells that must not be covered; an empty weight span means σ = 1 everywhere).
#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"

namespace dfcov::ctrl {

// visit(col, row, cell, q, weight) for each such cell, rows from the bottom.
template <typename Visit>
void for_each_weighted_cell(const GridSpec& grid, const CellWindow& window, Span<const float> weights,
                            Visit&& visit) {
  for (std::int32_t row = window.row_begin; row < window.row_end; ++row) {
    for (std::int32_t col = window.col_begin; col < window.col_end; ++col) {
      const std::size_t cell = grid.index(col, row);
      const double weight = weights.empty() ? 1.0 : static_cast<double>(weights[cell]);
      if (weight == 0.0) continue;
      visit(col, row, cell, grid.cell_centre(col, row), weight);
    }
  }
}

}  // namespace dfcov::ctrl
