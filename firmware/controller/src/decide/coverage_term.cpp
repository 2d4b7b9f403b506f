#include "dfcov/controller/decide/coverage_term.hpp"

#include "dfcov/controller/decide/partial_ctdf.hpp"
#include "dfcov/common/grid.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/task/task_field.hpp"
#include "dfcov/controller/task/weighted_cells.hpp"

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
  for_each_weighted_cell(grid, w, weights, [&](std::int32_t col, std::int32_t row, std::size_t cell, const Vec2& q,
                                              double weight) {
    const AdfSample mine = adf_sample(mine_adf, q);
    const double coverage = mine.value + others_coverage(overlapping, col, row, q);
    const CellCost c = cell_cost(cost, task.desired(cell, q), coverage);
    term.xi_local += weight * c.cost;
    term.gradient += (weight * c.dcost_dcoverage) * mine.gradient;
  });
  term.cells = w.cell_count();
  term.xi_local *= grid.cell_area_m2();
  term.gradient *= grid.cell_area_m2();
  return term;
}

}  // namespace dfcov::ctrl
