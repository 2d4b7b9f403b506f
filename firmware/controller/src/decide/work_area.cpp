#include "dfcov/controller/decide/work_area.hpp"

#include <algorithm>

#include "dfcov/controller/task/task_field.hpp"

namespace dfcov::ctrl {

namespace {
Box grown(const Box& box, double by_m) {
  return Box{box.min_x_m - by_m, box.min_y_m - by_m, box.max_x_m + by_m, box.max_y_m + by_m};
}

CellWindow clipped(const CellWindow& a, const CellWindow& b) {
  CellWindow w{std::max(a.col_begin, b.col_begin), std::min(a.col_end, b.col_end),
               std::max(a.row_begin, b.row_begin), std::min(a.row_end, b.row_end)};
  return w.empty() ? CellWindow{} : w;
}
}  // namespace

bool WorkArea::fits(const GridSpec& grid, const AdfParams& own, double reach_m) {
  const double half_m = adf_window(own, Pose{}).max_x_m + reach_m + grid.cell_m;
  // A span of w metres holds at most w/cell + 1 cell centres.
  return 2.0 * half_m / grid.cell_m + 1.0 <= static_cast<double>(kMaxWindowSideCells);
}

Status WorkArea::block_for(const GridSpec& grid, const AdfParams& own, const Pose& pose, double reach_m,
                           CellWindow& block) {
  // One cell of margin more than the reach: the window of the moved ADF is decided on cell
  // centres, so it may gain a cell beyond the grown box's rounding.
  block = grid.window_of(grown(adf_window(own, pose), reach_m + grid.cell_m));
  if (block.col_end - block.col_begin > kMaxWindowSideCells || block.row_end - block.row_begin > kMaxWindowSideCells) {
    return Status::capacity_exceeded;
  }
  return Status::ok;
}

Status WorkArea::prepare(const TaskField& task, Span<const float> weights, const PlacedAdf& own, double reach_m,
                         Span<const CoveringNeighbour> neighbours) {
  grid_ = task.grid();
  const Status s = block_for(grid_, own.params, own.pose, reach_m, block_);
  if (!is_ok(s)) {
    block_ = CellWindow{};
    return s;
  }
  neighbours_ = neighbours;
  bound_ready_ = false;
  overlapping_ = 0;
  const std::int32_t n = stride();
  const std::size_t cells = block_.cell_count();
  for (std::int32_t row = block_.row_begin; row < block_.row_end; ++row) {
    const std::size_t at = offset(block_.col_begin, row);
    task.desired_row(row, block_.col_begin, n, desired_.data() + at);
    if (weights.empty()) {
      for (std::int32_t i = 0; i < n; ++i) weight_[at + static_cast<std::size_t>(i)] = 1.0;
    } else {
      const float* w = weights.data() + grid_.index(block_.col_begin, row);
      for (std::int32_t i = 0; i < n; ++i) weight_[at + static_cast<std::size_t>(i)] = static_cast<double>(w[i]);
    }
  }
  for (std::size_t i = 0; i < cells; ++i) {
    others_[i] = 0.0;
    own_now_[i] = 0.0;
  }
  in_reach_ = 0;
  for (const CoveringNeighbour& n_j : neighbours) {
    const Box reach = grown(adf_window(n_j.adf.params, n_j.adf.pose), n_j.reach_m + grid_.cell_m);
    if (!clipped(grid_.window_of(reach), block_).empty()) ++in_reach_;
  }
  const CellBuffer others{others_.data(), block_};
  for (const CoveringNeighbour& n_j : neighbours) {
    const AdfRaster raster(prepare_adf(n_j.adf.params, n_j.adf.pose), grid_, block_);
    if (!raster.fits()) return Status::capacity_exceeded;
    if (raster.empty()) continue;
    ++overlapping_;
    (void)add_adf(raster, 1.0, others);
  }
  return Status::ok;
}

const double* WorkArea::neighbour_bound() {
  if (bound_ready_) return bound_.data();
  const std::size_t cells = block_.cell_count();
  for (std::size_t i = 0; i < cells; ++i) {
    bound_[i] = 0.0;
    count_[i] = 0.0;
  }
  for (const CoveringNeighbour& n_j : neighbours_) {
    // Its truncated ADF changes only inside its window grown by its reach (cells may enter
    // or leave the window there), by at most the Lipschitz bound plus the edge jump.
    const Box window = grown(adf_window(n_j.adf.params, n_j.adf.pose), n_j.reach_m + grid_.cell_m);
    const CellWindow w = clipped(grid_.window_of(window), block_);
    if (w.empty()) continue;
    const double b = adf_period_bound(n_j.adf.params, n_j.reach_m, n_j.turn_rad);
    for (std::int32_t row = w.row_begin; row < w.row_end; ++row) {
      double* out = bound_.data() + offset(w.col_begin, row);
      const std::int32_t width = w.col_end - w.col_begin;
      double* count = count_.data() + offset(w.col_begin, row);
      for (std::int32_t i = 0; i < width; ++i) {
        out[i] += b;
        count[i] += 1.0;
      }
    }
  }
  bound_ready_ = true;
  return bound_.data();
}

}  // namespace dfcov::ctrl
