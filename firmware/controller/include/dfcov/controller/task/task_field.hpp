#pragma once
// The agent's copy of d* on its own map. Static densities are rasterised once when the mission
// arrives and targets whenever one moves, so a tick only reads memory; time-varying tasks
// derive d* from the coverage estimate.
#include <array>
#include <cstddef>

#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/estimate/coverage_estimate.hpp"
#include "dfcov/controller/task/task_spec.hpp"

namespace dfcov::ctrl {

class TaskField {
 public:
  Status configure(const GridSpec& grid);
  // Replaces the task. A raster density must be supplied afterwards with set_raster.
  Status set_task(const TaskSpec& task);
  // One value per map cell, row-major; every value finite and ≥ 0.
  Status set_raster(Span<const float> values);
  Status move_target(std::size_t index, double x_m, double y_m);
  // Effective and persistent tasks read I from this estimate (not owned; must outlive the field).
  void attach_estimate(const CoverageEstimate* estimate) { estimate_ = estimate; }

  const GridSpec& grid() const { return grid_; }
  const TaskSpec& task() const { return task_; }
  bool ready() const { return ready_; }

  // The largest d* can be anywhere on the map (an upper bound for targets).
  double max_desired() const { return max_desired_; }

  // d* at map cell `cell` whose centre is q.
  double desired(std::size_t cell, const Vec2& q) const;
  // d* of `count` cells of one map row from column col_begin, into out (the window loops).
  void desired_row(std::int32_t row, std::int32_t col_begin, std::int32_t count, double* out) const;

 private:
  void rasterise_sinusoid();
  void rasterise_targets();

  GridSpec grid_{};
  TaskSpec task_{};
  bool configured_ = false;
  bool ready_ = false;
  double max_desired_ = 0.0;
  const CoverageEstimate* estimate_ = nullptr;
  // d* of the static density or of the targets. Doubles: the targets' sum is exact as the
  // straightforward evaluation would give it, and rasters read from files lose nothing.
  alignas(kHotBufferAlign) std::array<double, kMaxMapCells> raster_{};
};

}  // namespace dfcov::ctrl
