#pragma once
// [[faults]]: events that break the team on purpose, to test its robustness.
#include <optional>
#include <vector>

#include "scenario/agents_section.hpp"
#include "scenario/diagnostics.hpp"
#include "scenario/scenario.hpp"
#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

// `duration_s` is unset when [time] was wrong: fault times are then not judged.
std::vector<FaultSpec> read_faults(const TableView& root, const AgentsRead& agents,
                                   std::optional<double> duration_s, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
