#pragma once
// The `adf` table: an agent's (or a target's) descriptor function, docs/framework.md §2.
#include "dfcov/controller/adf/adf_params.hpp"
#include "scenario/diagnostics.hpp"
#include "scenario/origin.hpp"
#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

enum class AdfUse {
  complete,  // an agent's or a target's: required keys and the controller's rules apply
  partial,   // [defaults].adf: may leave keys to the agents, so only types and names are checked
};

struct AdfRead {
  ctrl::AdfParams params{};
  FieldOrigins origins;  // keyed by AdfParams field name
  bool ok = false;
};

// `view` may be layered (an agent's adf over defaults.adf). An absent view gives ok = false
// and no report: the caller names the table that lacks it.
AdfRead read_adf(const TableView& view, AdfUse use, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
