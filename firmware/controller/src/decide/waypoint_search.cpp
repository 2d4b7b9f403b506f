#include "dfcov/controller/decide/waypoint_search.hpp"

#include <algorithm>
#include <cmath>

#include "dfcov/controller/task/task_field.hpp"

namespace dfcov::ctrl {

bool WaypointSearch::find(const TaskField& task, const Vec2& from, double threshold, Span<const Vec2> claimed,
                          double exclusion_m, double now_s, Vec2& waypoint) {
  const GridSpec& grid = task.grid();
  const double required = task.task().required_coverage;
  const double decay = task.task().decay_rate_per_s;
  const std::int32_t block_cols = (grid.cols + kBlockSideCells - 1) / kBlockSideCells;
  const std::int32_t block_rows = (grid.rows + kBlockSideCells - 1) / kBlockSideCells;
  const double exclusion2 = exclusion_m * exclusion_m;
  blocks_scanned_ = 0;
  double best2 = -1.0;
  for (std::int32_t br = 0; br < block_rows; ++br) {
    for (std::int32_t bc = 0; bc < block_cols; ++bc) {
      Block& block = blocks_[static_cast<std::size_t>(br * block_cols + bc)];
      const std::int32_t col0 = bc * kBlockSideCells;
      const std::int32_t row0 = br * kBlockSideCells;
      const std::int32_t col1 = std::min(col0 + kBlockSideCells, grid.cols);
      const std::int32_t row1 = std::min(row0 + kBlockSideCells, grid.rows);
      if (known_) {
        // d* = C* − Î and Î decays at most by e^(δΔt) since the scan.
        const double fade = decay < 0.0 ? std::exp(decay * (now_s - block.scanned_s)) : 1.0;
        const double worst = required - (required - block.max_desired) * fade;
        if (!(worst > threshold)) continue;
      }
      // The nearest cell centre of the block: skip it when it cannot beat the best so far.
      const Vec2 lo = grid.cell_centre(col0, row0);
      const Vec2 hi = grid.cell_centre(col1 - 1, row1 - 1);
      const double gx = std::max(0.0, std::max(lo.x() - from.x(), from.x() - hi.x()));
      const double gy = std::max(0.0, std::max(lo.y() - from.y(), from.y() - hi.y()));
      if (known_ && best2 >= 0.0 && gx * gx + gy * gy >= best2) continue;
      ++blocks_scanned_;
      double block_max = 0.0;
      for (std::int32_t row = row0; row < row1; ++row) {
        for (std::int32_t col = col0; col < col1; ++col) {
          const Vec2 q = grid.cell_centre(col, row);
          const double desired = task.desired(grid.index(col, row), q);
          block_max = std::max(block_max, desired);
          if (!(desired > threshold)) continue;
          const double distance2 = (q - from).squaredNorm();
          if (best2 >= 0.0 && distance2 >= best2) continue;
          bool taken = false;
          for (const Vec2& c : claimed) taken = taken || (q - c).squaredNorm() < exclusion2;
          if (taken) continue;
          best2 = distance2;
          waypoint = q;
        }
      }
      block.max_desired = block_max;
      block.scanned_s = now_s;
    }
  }
  known_ = true;
  return best2 >= 0.0;
}

}  // namespace dfcov::ctrl
