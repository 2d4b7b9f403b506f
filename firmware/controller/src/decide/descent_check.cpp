#include "dfcov/controller/decide/descent_check.hpp"

#include <algorithm>

#include "dfcov/controller/decide/partial_ctdf.hpp"
#include "dfcov/common/grid.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/task/task_field.hpp"
#include "dfcov/controller/task/weighted_cells.hpp"

namespace dfcov::ctrl {

namespace {
double barrier_sum(const CollisionRadii& radii, const Vec2& own, Span<const Vec2> nearby) {
  double sum = 0.0;
  for (const Vec2& other : nearby) sum += collision_barrier(radii, (own - other).norm());
  return 2.0 * sum;  // v counts every pair twice, as its gradient does
}
}  // namespace

PotentialChange potential_change(const TaskField& task, const CostParams& cost, Span<const float> weights,
                        const AdfParams& own, const Pose& now, const Pose& next,
                        Span<const PlacedAdf> neighbours, Span<const Vec2> nearby,
                        const CollisionRadii& radii, double coverage_gain, double collision_gain,
                        double penalty_curvature) {
  const GridSpec& grid = task.grid();
  const WindowedAdf own_now = window_on(grid, prepare_adf(own, now));
  const WindowedAdf own_next = window_on(grid, prepare_adf(own, next));
  const Box& box_now = own_now.adf.window;
  const Box& box_next = own_next.adf.window;
  const Box both{std::min(box_now.min_x_m, box_next.min_x_m), std::min(box_now.min_y_m, box_next.min_y_m),
                 std::max(box_now.max_x_m, box_next.max_x_m), std::max(box_now.max_y_m, box_next.max_y_m)};

  OverlappingAdfs overlapping;
  collect_overlapping(grid, neighbours, both, overlapping);

  double xi_change = 0.0;
  double squared_change = 0.0;
  const CellWindow w = grid.window_of(both);
  for_each_weighted_cell(grid, w, weights, [&](std::int32_t col, std::int32_t row, std::size_t cell, const Vec2& q,
                                              double weight) {
    const double mine_now = own_now.value_at(col, row, q);
    const double mine_next = own_next.value_at(col, row, q);
    if (mine_now == mine_next) return;
    const double others = others_coverage(overlapping, col, row, q);
    // Only the neighbours whose windows hold this cell can add a cross term here.
    const double delta = mine_next - mine_now;
    squared_change += weight * delta * delta * covering_count(overlapping, col, row);
    const double desired = task.desired(cell, q);
    xi_change += weight * (cell_cost(cost, desired, others + mine_next).cost -
                           cell_cost(cost, desired, others + mine_now).cost);
  });
  xi_change *= grid.cell_area_m2();
  squared_change *= grid.cell_area_m2();
  const double v_change =
      barrier_sum(radii, next.position(), nearby) - barrier_sum(radii, now.position(), nearby);
  PotentialChange change;
  change.own = coverage_gain * xi_change + collision_gain * v_change;
  change.interaction = coverage_gain * 0.5 * penalty_curvature * squared_change;
  return change;
}

}  // namespace dfcov::ctrl
