#pragma once
// [collision]: the safety radius r and the detection radius R shared by every agent.
#include <optional>

#include "dfcov/controller/decide/collision_term.hpp"
#include "scenario/diagnostics.hpp"
#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

// The radii when valid; an absent [collision] gives the defaults.
std::optional<ctrl::CollisionRadii> read_collision(const TableView& collision, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
