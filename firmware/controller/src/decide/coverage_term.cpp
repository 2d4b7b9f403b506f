#include "dfcov/controller/decide/coverage_term.hpp"

#include "dfcov/controller/decide/partial_ctdf.hpp"
#include "dfcov/common/grid.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/task/task_field.hpp"

namespace dfcov::ctrl {

CoverageTerm coverage_term(const TaskField& task, const CostParams& cost, Span<const float> weights,
                           const PlacedAdf& own, Span<const PlacedAdf> neighbours) {
  const GridSpec& grid = task.grid();
  const PreparedAdf mine_adf = prepare_adf(own.params, own.pose);
  const Box own_box = mine_adf.window;

  OverlappingAdfs overlapping;
  collect_overlapping(grid, neighbours, own_box, overlapping);

  CoverageTerm term;
  term.neighbours_overlapping = overlapping.size();
  const CellWindow w = grid.window_of(own_box);
  for (std::int32_t row = w.row_begin; row < w.row_end; ++row) {
    for (std::int32_t col = w.col_begin; col < w.col_end; ++col) {
      const std::size_t cell = grid.index(col, row);
      const double weight = weights.empty() ? 1.0 : static_cast<double>(weights[cell]);
      if (weight == 0.0) continue;
      const Vec2 q = grid.cell_centre(col, row);
      const AdfSample mine = adf_sample(mine_adf, q);
      const double coverage = mine.value + others_coverage(overlapping, col, row, q);
      const CellCost c = cell_cost(cost, task.desired(cell, q), coverage);
      term.xi_local += weight * c.cost;
      term.gradient += (weight * c.dcost_dcoverage) * mine.gradient;
    }
  }
  term.cells = w.cell_count();
  term.xi_local *= grid.cell_area_m2();
  term.gradient *= grid.cell_area_m2();
  return term;
}

}  // namespace dfcov::ctrl
