#pragma once
// [connectivity]: the team's connectivity control (thesis §2.5, docs/framework.md §12). Its
// real-valued keys are the rows of ctrl::kConnectivityRealFields, read by walking that table.
#include <cstddef>
#include <optional>

#include "dfcov/controller/connect/connectivity_params.hpp"
#include "scenario/diagnostics.hpp"
#include "scenario/scenario.hpp"
#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

// What the section is judged against; each is unset when its own section was wrong.
struct ConnectivityContext {
  std::size_t team_size = 0;  // how many [[agents]] the file lists
  std::optional<CommsSpec> comms;
  std::optional<double> period_s;
};

struct ConnectivityRead {
  bool written = false;  // the file has a [connectivity] table
  // When written and valid: the team's parameters, team_size set, leader false (each agent
  // says for itself).
  std::optional<ctrl::ConnectivityParams> params;
};

ConnectivityRead read_connectivity(const TableView& connectivity, const ConnectivityContext& context,
                                   Diagnostics& diag);

// How many entries [[agents]] has (0 when it is missing or not an array; read_agents reports that).
std::size_t count_listed_agents(const TableView& root);

}  // namespace dfcov::sim::scenario_read
