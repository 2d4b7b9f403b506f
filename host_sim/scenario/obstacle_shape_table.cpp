#include "scenario/obstacle_shape_table.hpp"

#include <cmath>
#include <iterator>
#include <string>

#include "scenario/point_list.hpp"
#include "scenario/toml_fields.hpp"
#include "world/polygon_check.hpp"

namespace dfcov::sim::scenario_read {

namespace {

constexpr std::string_view kKindNames[] = {"circle", "rectangle", "polygon"};
enum Kind : std::size_t { kCircle = 0, kRectangle = 1, kPolygon = 2 };

std::optional<Vec2> read_point(const TableView& view, const char* key, Diagnostics& diag) {
  const auto numbers = get_numbers(view, key, 2, Need::required, diag);
  if (!numbers.value) return std::nullopt;
  return Vec2((*numbers.value)[0], (*numbers.value)[1]);
}

std::optional<ObstacleShape> read_circle(const TableView& view, Diagnostics& diag) {
  const std::optional<Vec2> centre = read_point(view, "center_m", diag);
  const Field<double> radius = get_number(view, "radius_m", Need::required, diag);
  if (radius.value && !(*radius.value > 0.0)) {
    diag.error(radius.origin.place, radius.origin.path + ": must be > 0, got " + format_number(*radius.value));
    return std::nullopt;
  }
  if (!centre || !radius.value) return std::nullopt;
  return circle_shape(*centre, *radius.value);
}

std::optional<ObstacleShape> read_rectangle(const TableView& view, Diagnostics& diag) {
  const std::optional<Vec2> min = read_point(view, "min_m", diag);
  const auto max_field = get_numbers(view, "max_m", 2, Need::required, diag);
  const Field<double> angle = get_number(view, "angle_deg", Need::optional, diag);
  if (!min || !max_field.value || (angle.present && !angle.value)) return std::nullopt;
  const Vec2 max((*max_field.value)[0], (*max_field.value)[1]);
  if (!(max.x() > min->x() && max.y() > min->y())) {
    diag.error(max_field.origin.place, max_field.origin.path + ": must be above and to the right of min_m (" +
                                           format_number(min->x()) + ", " + format_number(min->y()) + "), got (" +
                                           format_number(max.x()) + ", " + format_number(max.y()) + ")");
    return std::nullopt;
  }
  return rectangle_shape(*min, max, angle.value.value_or(0.0) * kPi / 180.0);
}

std::string polygon_problem_text(const PolygonCheck& check) {
  switch (check.problem) {
    case PolygonProblem::none: return {};
    case PolygonProblem::too_few_vertices: return "needs at least 3 points";
    case PolygonProblem::repeated_vertex:
      return "points " + std::to_string(check.vertex_a) + " and " + std::to_string(check.vertex_b) +
             " are the same point";
    case PolygonProblem::edges_meet:
      return "is not a simple polygon: its edge from point " + std::to_string(check.vertex_a) +
             " and its edge from point " + std::to_string(check.vertex_b) + " meet or overlap";
  }
  return "is not a simple polygon";
}

std::optional<ObstacleShape> read_polygon(const TableView& view, Diagnostics& diag) {
  const Field<std::vector<Vec2>> points = get_points(view, "points_m", 3, Need::required, diag);
  if (!points.value) return std::nullopt;
  const PolygonCheck check = check_polygon(*points.value);
  if (check.problem != PolygonProblem::none) {
    diag.error(points.origin.place, points.origin.path + ": " + polygon_problem_text(check));
    return std::nullopt;
  }
  return polygon_shape(*points.value);
}

}  // namespace

std::string_view shape_kind_name(std::size_t kind) { return kKindNames[kind]; }

const std::vector<std::string_view>& all_shape_keys() {
  static const std::vector<std::string_view> keys = {"kind",  "center_m",  "radius_m", "min_m",
                                                     "max_m", "angle_deg", "points_m"};
  return keys;
}

std::vector<std::string_view> shape_keys(std::optional<std::size_t> kind) {
  if (!kind) return all_shape_keys();
  switch (*kind) {
    case kCircle: return {"kind", "center_m", "radius_m"};
    case kRectangle: return {"kind", "min_m", "max_m", "angle_deg"};
    default: return {"kind", "points_m"};
  }
}

ShapeRead read_obstacle_shape(const TableView& obstacle, Diagnostics& diag) {
  ShapeRead out;
  const Field<std::size_t> kind =
      get_choice(obstacle, "kind", {kKindNames[0], kKindNames[1], kKindNames[2]}, Need::required, diag);
  out.kind = kind.value;
  if (!kind.value) return out;
  switch (*kind.value) {
    case kCircle: out.shape = read_circle(obstacle, diag); break;
    case kRectangle: out.shape = read_rectangle(obstacle, diag); break;
    default: out.shape = read_polygon(obstacle, diag); break;
  }
  return out;
}

}  // namespace dfcov::sim::scenario_read
