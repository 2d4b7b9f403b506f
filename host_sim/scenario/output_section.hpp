#pragma once
// [output]: what the run draws besides its logs.
#include <optional>
#include <vector>

#include "scenario/diagnostics.hpp"
#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

struct OutputRead {
  std::vector<double> task_map_times_s;
};

// `duration_s` is unset when [time] was wrong; then no default times are made and the given
// ones are not judged.
OutputRead read_output(const TableView& output, std::optional<double> duration_s, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
