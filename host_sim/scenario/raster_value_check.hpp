#pragma once
// Whether one raster value is a valid density, as the controller's TaskField::set_raster
// judges it (so the rule lives in one place).
#include <memory>

#include "dfcov/common/status.hpp"
#include "dfcov/controller/task/task_field.hpp"

namespace dfcov::sim::scenario_read {

class RasterValueCheck {
 public:
  RasterValueCheck();
  Status check(float value);

 private:
  // A TaskField holds a whole map; on the heap, not the stack.
  std::unique_ptr<ctrl::TaskField> field_;
};

}  // namespace dfcov::sim::scenario_read
