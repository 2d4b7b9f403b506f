#include "dfcov/controller/decide/coverage_term.hpp"

#include "dfcov/common/fixed_vector.hpp"
#include "dfcov/common/grid.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/task/task_field.hpp"

namespace dfcov::ctrl {

namespace {
struct Overlapping {
  const PlacedAdf* adf;
  Box window;
};
}  // namespace

CoverageTerm coverage_term(const TaskField& task, const CostParams& cost, Span<const float> weights,
                           const PlacedAdf& own, Span<const PlacedAdf> neighbours) {
  const GridSpec& grid = task.grid();
  const Box own_box = adf_window(own.params, own.pose);

  FixedVector<Overlapping, kMaxNeighbours> overlapping;
  for (const PlacedAdf& other : neighbours) {
    const Box box = adf_window(other.params, other.pose);
    if (box.overlaps(own_box)) (void)overlapping.push_back(Overlapping{&other, box});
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
      const AdfSample mine = adf_sample(own.params, own.pose, q);
      double coverage = mine.value;
      for (const Overlapping& other : overlapping) {
        // The same window rule as accumulate_adf, so local and global ξ agree cell by cell.
        if (q.x() >= other.window.min_x_m && q.x() <= other.window.max_x_m &&
            q.y() >= other.window.min_y_m && q.y() <= other.window.max_y_m) {
          coverage += adf_value(other.adf->params, other.adf->pose, q);
        }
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
