#include "scenario/obstacles_section.hpp"

#include <algorithm>
#include <string>

#include "scenario/obstacle_motion_table.hpp"
#include "scenario/obstacle_shape_table.hpp"
#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

namespace {

std::vector<std::string_view> keys_for(std::optional<std::size_t> kind) {
  std::vector<std::string_view> keys = shape_keys(kind);
  keys.insert(keys.end(), motion_keys().begin(), motion_keys().end());
  return keys;
}

// A bouncing obstacle is reflected where its bounding box meets the boundary, so it must
// start inside the world.
void check_bounce_room(const ObstacleSpec& spec, const Origin& velocity, const GridSpec& grid, Diagnostics& diag) {
  const Box shape = bounding_box(spec.shape);
  const Box world = grid.bounds();
  if (shape.min_x_m >= world.min_x_m && shape.max_x_m <= world.max_x_m && shape.min_y_m >= world.min_y_m &&
      shape.max_y_m <= world.max_y_m) {
    return;
  }
  diag.error(velocity.place, velocity.path + ": an obstacle that bounces off the world's boundary must start "
                                             "inside the world, but its shape spans x in [" +
                                 format_number(shape.min_x_m) + ", " + format_number(shape.max_x_m) + "], y in [" +
                                 format_number(shape.min_y_m) + ", " + format_number(shape.max_y_m) +
                                 "] and the world x in [" + format_number(world.min_x_m) + ", " +
                                 format_number(world.max_x_m) + "], y in [" + format_number(world.min_y_m) + ", " +
                                 format_number(world.max_y_m) + "]");
}

struct Bound {
  std::optional<double> written_mps;
  std::string path = "obstacles_defaults.speed_bound_mps";
};

Bound read_bound(const TableView& defaults, Diagnostics& diag) {
  Bound bound;
  check_keys(defaults, {"speed_bound_mps"}, diag);
  const Field<double> speed = get_number(defaults, "speed_bound_mps", Need::optional, diag);
  if (speed.value && *speed.value < 0.0) {
    diag.error(speed.origin.place, speed.origin.path + ": must be ≥ 0, got " + format_number(*speed.value));
  } else {
    bound.written_mps = speed.value;
  }
  return bound;
}

}  // namespace

ObstaclesRead read_obstacles(const TableView& root, const std::optional<GridSpec>& grid, Diagnostics& diag) {
  ObstaclesRead out;
  const std::size_t errors_before = diag.count();
  const Bound bound = read_bound(root.sub("obstacles_defaults", diag), diag);

  std::vector<Origin> speed_origins;
  const TableView::Found found = root.find("obstacles");
  const toml::array* list = found.node != nullptr ? found.node->as_array() : nullptr;
  if (found.node != nullptr && list == nullptr) {
    diag.error(place_of(*found.node), "obstacles: expected an array of tables ([[obstacles]]), got " +
                                          std::string(type_phrase(found.node->type())));
  }
  for (std::size_t i = 0; list != nullptr && i < list->size(); ++i) {
    const toml::node& node = *list->get(i);
    const std::string path = index_path("obstacles", i);
    const toml::table* table = node.as_table();
    if (table == nullptr) {
      diag.error(place_of(node), path + ": expected a table, got " + type_phrase(node.type()));
      continue;
    }
    const TableView obstacle(*table, path);
    const ShapeRead shape = read_obstacle_shape(obstacle, diag);
    const std::string kind_note =
        shape.kind ? "not a key of kind = \"" + std::string(shape_kind_name(*shape.kind)) + '"' : std::string();
    check_keys(obstacle, keys_for(shape.kind), diag, all_shape_keys(), kind_note);
    const MotionRead motion = read_obstacle_motion(obstacle, diag);
    if (!shape.shape || !motion.motion) continue;
    ObstacleSpec spec{*shape.shape, *motion.motion};
    if (spec.motion.kind == MotionKind::velocity && grid) check_bounce_room(spec, motion.speed_origin, *grid, diag);
    out.obstacles.push_back(std::move(spec));
    out.indices.push_back(i);
    out.lines.push_back(obstacle.place().line);
    speed_origins.push_back(motion.speed_origin);
  }

  double fastest = 0.0;
  for (const ObstacleSpec& o : out.obstacles) fastest = std::max(fastest, speed_of(o.motion));
  out.speed_bound_mps = bound.written_mps.value_or(fastest);
  for (std::size_t k = 0; k < out.obstacles.size() && bound.written_mps; ++k) {
    const double speed = speed_of(out.obstacles[k].motion);
    if (speed <= *bound.written_mps) continue;
    diag.error(speed_origins[k].place,
               speed_origins[k].path + ": a speed of " + format_number(speed) + " m/s is above " + bound.path +
                   " = " + format_number(*bound.written_mps) +
                   " m/s, the bound every agent is given (raise the bound or slow the obstacle)");
  }
  out.ok = diag.count() == errors_before;
  return out;
}

}  // namespace dfcov::sim::scenario_read
