#pragma once
// [task] with its [[task.targets]]: the Task Descriptor Function d*, docs/framework.md §3.
#include <filesystem>
#include <optional>
#include <vector>

#include "dfcov/common/grid.hpp"
#include "dfcov/controller/task/task_spec.hpp"
#include "scenario/diagnostics.hpp"
#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

struct TaskRead {
  ctrl::TaskSpec spec{};
  std::vector<float> raster;  // a raster density, row-major, row 0 at the bottom
};

// `grid` is needed to read a raster (its size must match); `base_dir` is the scenario file's
// folder, against which a relative raster path is taken.
std::optional<TaskRead> read_task(const TableView& task, const std::optional<GridSpec>& grid,
                                  const std::filesystem::path& base_dir, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
