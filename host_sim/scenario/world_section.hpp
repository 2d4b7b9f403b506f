#pragma once
// [world]: the operational area and the map grid laid over it.
#include <optional>

#include "dfcov/common/grid.hpp"
#include "scenario/diagnostics.hpp"
#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

// The grid, when [world] is complete and valid.
std::optional<GridSpec> read_world(const TableView& world, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
