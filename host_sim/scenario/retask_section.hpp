#pragma once
// [[retask]]: a run-time mission change. At at_s the team gets a new Mission (a new
// mission_id) whose task has the keys of [task]; the cost stays the scenario's.
#include <filesystem>
#include <optional>
#include <vector>

#include "dfcov/common/grid.hpp"
#include "scenario/diagnostics.hpp"
#include "scenario/scenario.hpp"
#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

// In time order; a time outside [0, duration] is an error (when the duration is known).
std::vector<RetaskSpec> read_retasks(const TableView& root, const std::optional<GridSpec>& grid,
                                     const std::filesystem::path& base_dir, std::optional<double> duration_s,
                                     Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
