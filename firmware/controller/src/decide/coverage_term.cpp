#include "dfcov/controller/decide/coverage_term.hpp"

#include "dfcov/common/fixed_vector.hpp"
#include "dfcov/common/grid.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/task/task_field.hpp"

namespace dfcov::ctrl {

CoverageTerm coverage_term(const TaskField& task, const CostParams& cost, Span<const float> weights,
                           const PlacedAdf& own, Span<const PlacedAdf> neighbours) {
  const GridSpec& grid = task.grid();
  const PreparedAdf mine_adf = prepare_adf(own.params, own.pose);
  const Box own_box = mine_adf.window;

  FixedVector<PreparedAdf, kMaxNeighbours> overlapping;
  for (const PlacedAdf& other : neighbours) {
    const PreparedAdf prepared = prepare_adf(other.params, other.pose);
    if (prepared.window.overlaps(own_box)) (void)overlapping.push_back(prepared);
  }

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
      double coverage = mine.value;
      for (const PreparedAdf& other : overlapping) {
        // The same window rule as accumulate_adf, so local and global ξ agree cell by cell.
        if (other.window_contains(q)) coverage += adf_value(other, q);
      }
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
