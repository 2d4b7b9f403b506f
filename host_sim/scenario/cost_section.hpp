#pragma once
// [cost]: the task error and penalty of the cost ξ, docs/framework.md §4.
#include <optional>

#include "dfcov/controller/task/cost.hpp"
#include "scenario/diagnostics.hpp"
#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

// The parameters when valid; an absent [cost] gives the defaults.
std::optional<ctrl::CostParams> read_cost(const TableView& cost, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
