#pragma once
// A key holding a list of points, [[x, y], [x, y], ...] (polygon corners, a path).
#include <cstddef>
#include <string_view>
#include <vector>

#include "dfcov/common/geometry.hpp"
#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

// At least `min_count` points, each an array of exactly two finite numbers; every bad element
// is reported at its own place ("obstacles[2].points_m[1][0]").
Field<std::vector<Vec2>> get_points(const TableView& view, std::string_view key, std::size_t min_count,
                                    Need need, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
