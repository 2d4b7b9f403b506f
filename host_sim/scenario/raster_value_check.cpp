#include "scenario/raster_value_check.hpp"

namespace dfcov::sim::scenario_read {

RasterValueCheck::RasterValueCheck() : field_(std::make_unique<ctrl::TaskField>()) {
  // A one-cell map with a raster task: set_raster then judges exactly one value.
  GridSpec one_cell;
  one_cell.cols = 1;
  one_cell.rows = 1;
  ctrl::TaskSpec raster_task;
  raster_task.kind = ctrl::TaskKind::static_density;
  raster_task.density_source = ctrl::DensitySource::raster;
  (void)field_->configure(one_cell);
  (void)field_->set_task(raster_task);
}

Status RasterValueCheck::check(float value) { return field_->set_raster(Span<const float>(&value, 1)); }

}  // namespace dfcov::sim::scenario_read
