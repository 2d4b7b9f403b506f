#pragma once
// The shape keys of one [[obstacles]] entry: kind = "circle" (center_m, radius_m),
// "rectangle" (min_m, max_m, angle_deg) or "polygon" (points_m, a simple polygon).
#include <optional>
#include <string_view>
#include <vector>

#include "scenario/diagnostics.hpp"
#include "scenario/table_view.hpp"
#include "world/obstacle_shapes.hpp"

namespace dfcov::sim::scenario_read {

// The shape keys `kind` allows (with "kind" itself); every shape key of any kind otherwise.
std::vector<std::string_view> shape_keys(std::optional<std::size_t> kind);
const std::vector<std::string_view>& all_shape_keys();

struct ShapeRead {
  std::optional<std::size_t> kind;    // index into the kind names, when readable
  std::optional<ObstacleShape> shape; // when every key was right
};

ShapeRead read_obstacle_shape(const TableView& obstacle, Diagnostics& diag);

// "circle", "rectangle", "polygon".
std::string_view shape_kind_name(std::size_t kind);

}  // namespace dfcov::sim::scenario_read
