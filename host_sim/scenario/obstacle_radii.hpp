#pragma once
// The obstacle radii of [collision]: r_o = obstacle_safety_m, R_o = obstacle_detection_m.
#include <optional>

#include "dfcov/controller/decide/obstacle_term.hpp"
#include "scenario/diagnostics.hpp"
#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

// The radii when valid (each > 0, R_o > r_o); an absent key keeps the default.
std::optional<ctrl::ObstacleRadii> read_obstacle_radii(const TableView& collision, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
