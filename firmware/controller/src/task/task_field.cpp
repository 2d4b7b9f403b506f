#include "dfcov/controller/task/task_field.hpp"

#include <algorithm>
#include <cmath>

#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/adf/adf_raster.hpp"

namespace dfcov::ctrl {

Status TaskField::configure(const GridSpec& grid) {
  const Status s = grid.validate(kMaxMapCells);
  if (!is_ok(s)) return s;
  grid_ = grid;
  configured_ = true;
  ready_ = false;
  return Status::ok;
}

Status TaskField::set_task(const TaskSpec& task) {
  if (!configured_) return Status::not_configured;
  const Status s = validate(task);
  if (!is_ok(s)) return s;
  task_ = task;
  ready_ = true;
  max_desired_ = 0.0;
  if (task_.kind == TaskKind::uniform) max_desired_ = task_.uniform_level;
  if (is_time_varying(task_.kind)) max_desired_ = task_.required_coverage;
  if (task_.kind == TaskKind::target_assignment) {
    for (const Target& target : task_.targets) max_desired_ += target.descriptor.amplitude;
  }
  if (task_.kind == TaskKind::target_assignment) rasterise_targets();
  if (task_.kind == TaskKind::static_density) {
    if (task_.density_source == DensitySource::sinusoid) {
      rasterise_sinusoid();
    } else {
      ready_ = false;  // waits for set_raster
    }
  }
  return Status::ok;
}

Status TaskField::set_raster(Span<const float> values) {
  if (!configured_) return Status::not_configured;
  if (task_.kind != TaskKind::static_density || task_.density_source != DensitySource::raster) {
    return Status::invalid_argument;
  }
  if (values.size() != grid_.cell_count()) return Status::invalid_argument;
  for (float v : values) {
    if (!std::isfinite(v)) return Status::not_finite;
    if (v < 0.0f) return Status::invalid_argument;
  }
  max_desired_ = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    raster_[i] = static_cast<double>(values[i]);
    max_desired_ = std::max(max_desired_, static_cast<double>(values[i]));
  }
  ready_ = true;
  return Status::ok;
}

Status TaskField::move_target(std::size_t index, double x_m, double y_m) {
  if (task_.kind != TaskKind::target_assignment) return Status::invalid_argument;
  if (index >= task_.targets.size()) return Status::unknown_id;
  if (!std::isfinite(x_m) || !std::isfinite(y_m)) return Status::not_finite;
  task_.targets[index].x_m = x_m;
  task_.targets[index].y_m = y_m;
  rasterise_targets();
  return Status::ok;
}

void TaskField::rasterise_targets() {
  const std::size_t n = grid_.cell_count();
  for (std::size_t i = 0; i < n; ++i) raster_[i] = 0.0;
  const CellBuffer map{raster_.data(), grid_.whole()};
  for (const Target& target : task_.targets) {
    const PreparedAdf adf = prepare_adf(target.descriptor, Pose{target.x_m, target.y_m, 0.0});
    const AdfRaster raster(adf, grid_, grid_.whole());
    if (add_adf(raster, 1.0, map)) continue;
    // A descriptor wider than the row kernel: cell by cell (a mission arrives, no tick).
    const CellWindow w = grid_.window_of(adf.window);
    for (std::int32_t row = w.row_begin; row < w.row_end; ++row) {
      for (std::int32_t col = w.col_begin; col < w.col_end; ++col) {
        raster_[grid_.index(col, row)] += adf_value(adf, grid_.cell_centre(col, row));
      }
    }
  }
}

void TaskField::rasterise_sinusoid() {
  const SinusoidDensity& s = task_.sinusoid;
  for (std::int32_t row = 0; row < grid_.rows; ++row) {
    for (std::int32_t col = 0; col < grid_.cols; ++col) {
      const Vec2 q = grid_.cell_centre(col, row);
      const double value = s.offset + s.amplitude * (std::sin(s.wavenumber_per_m * (q.x() + q.y())) +
                                                     std::cos(s.wavenumber_per_m * (q.x() - q.y())));
      raster_[grid_.index(col, row)] = value;
      if (value > max_desired_) max_desired_ = value;
    }
  }
}

double TaskField::desired(std::size_t cell, const Vec2&) const {
  switch (task_.kind) {
    case TaskKind::uniform: return task_.uniform_level;
    case TaskKind::static_density:
    case TaskKind::target_assignment: return raster_[cell];
    case TaskKind::effective:
    case TaskKind::persistent: {
      // Without an estimate nothing is known to be covered yet.
      const double attained = estimate_ != nullptr ? estimate_->value(cell) : 0.0;
      return attained < task_.required_coverage ? task_.required_coverage - attained : 0.0;
    }
  }
  return 0.0;
}

}  // namespace dfcov::ctrl

namespace dfcov::ctrl {

void TaskField::desired_row(std::int32_t row, std::int32_t col_begin, std::int32_t count, double* out) const {
  const std::size_t first = grid_.index(col_begin, row);
  switch (task_.kind) {
    case TaskKind::uniform:
      for (std::int32_t i = 0; i < count; ++i) out[i] = task_.uniform_level;
      return;
    case TaskKind::static_density:
    case TaskKind::target_assignment:
      for (std::int32_t i = 0; i < count; ++i) out[i] = raster_[first + static_cast<std::size_t>(i)];
      return;
    case TaskKind::effective:
    case TaskKind::persistent: {
      const double required = task_.required_coverage;
      if (estimate_ == nullptr) {
        for (std::int32_t i = 0; i < count; ++i) out[i] = required;
        return;
      }
      estimate_->missing_row(first, count, required, out);
      return;
    }
  }
}

}  // namespace dfcov::ctrl
