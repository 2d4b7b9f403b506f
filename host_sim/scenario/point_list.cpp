#include "scenario/point_list.hpp"

#include <string>

namespace dfcov::sim::scenario_read {

Field<std::vector<Vec2>> get_points(const TableView& view, std::string_view key, std::size_t min_count,
                                    Need need, Diagnostics& diag) {
  Field<std::vector<Vec2>> field;
  const toml::node* node = locate(view, key, need, diag, field);
  if (node == nullptr) return field;
  const std::string& at = field.origin.path;
  const std::string shape = "an array of [x, y] points";
  const toml::array* array = node->as_array();
  if (array == nullptr) {
    diag.error(field.origin.place, at + ": expected " + shape + ", got " + type_phrase(node->type()));
    return field;
  }
  if (array->size() < min_count) {
    diag.error(field.origin.place, at + ": expected at least " + std::to_string(min_count) +
                                       " points, got " + std::to_string(array->size()));
    return field;
  }
  std::vector<Vec2> points;
  bool ok = true;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& element = *array->get(i);
    const std::string path = index_path(at, i);
    const toml::array* pair = element.as_array();
    if (pair == nullptr || pair->size() != 2) {
      diag.error(place_of(element), path + ": expected [x, y], got " +
                                        (pair ? std::to_string(pair->size()) + " numbers" : type_phrase(element.type())));
      ok = false;
      continue;
    }
    const std::optional<double> x = number_of(*pair->get(0), index_path(path, 0), diag);
    const std::optional<double> y = number_of(*pair->get(1), index_path(path, 1), diag);
    ok = ok && x && y;
    points.emplace_back(x.value_or(0.0), y.value_or(0.0));
  }
  if (ok) field.value = std::move(points);
  return field;
}

}  // namespace dfcov::sim::scenario_read
