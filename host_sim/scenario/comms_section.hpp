#pragma once
// [comms]: how messages travel between agents in the simulator (range, delay, loss, tiles).
#include <optional>

#include "scenario/diagnostics.hpp"
#include "scenario/scenario.hpp"
#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

// The settings when valid; an absent [comms] gives the defaults (unlimited range, no delay,
// no loss).
std::optional<CommsSpec> read_comms(const TableView& comms, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
