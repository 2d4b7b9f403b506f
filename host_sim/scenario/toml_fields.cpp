#include "scenario/toml_fields.hpp"

#include <algorithm>
#include <cmath>

#include "scenario/key_suggestion.hpp"

namespace dfcov::sim::scenario_read {

namespace {

void report_type(const toml::node& node, const std::string& path, const char* expected,
                 Diagnostics& diag) {
  diag.error(place_of(node), path + ": expected " + expected + ", got " + type_phrase(node.type()));
}

std::string table_name(const TableView& view) {
  return view.path().empty() ? std::string("at the top level") : "in " + view.path();
}

}  // namespace

std::optional<double> number_of(const toml::node& node, const std::string& path, Diagnostics& diag) {
  double value = 0.0;
  if (const auto* i = node.as_integer()) {
    value = static_cast<double>(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    value = f->get();
  } else {
    report_type(node, path, "a number", diag);
    return std::nullopt;
  }
  // TOML has nan and inf literals; no quantity of a scenario may be one.
  if (!std::isfinite(value)) {
    diag.error(place_of(node), path + ": must be a finite number, got " + format_number(value));
    return std::nullopt;
  }
  return value;
}

Field<double> get_number(const TableView& view, std::string_view key, Need need, Diagnostics& diag) {
  Field<double> field;
  if (const toml::node* node = locate(view, key, need, diag, field)) {
    field.value = number_of(*node, field.origin.path, diag);
  }
  return field;
}

Field<std::int64_t> get_integer(const TableView& view, std::string_view key, Need need,
                                Diagnostics& diag) {
  Field<std::int64_t> field;
  if (const toml::node* node = locate(view, key, need, diag, field)) {
    if (const auto* i = node->as_integer()) {
      field.value = i->get();
    } else {
      report_type(*node, field.origin.path, "an integer", diag);
    }
  }
  return field;
}

Field<std::string> get_string(const TableView& view, std::string_view key, Need need,
                              Diagnostics& diag) {
  Field<std::string> field;
  if (const toml::node* node = locate(view, key, need, diag, field)) {
    if (const auto* s = node->as_string()) {
      field.value = s->get();
    } else {
      report_type(*node, field.origin.path, "a string", diag);
    }
  }
  return field;
}

Field<bool> get_bool(const TableView& view, std::string_view key, Need need, Diagnostics& diag) {
  Field<bool> field;
  if (const toml::node* node = locate(view, key, need, diag, field)) {
    if (const auto* b = node->as_boolean()) {
      field.value = b->get();
    } else {
      report_type(*node, field.origin.path, "true or false", diag);
    }
  }
  return field;
}

Field<std::vector<double>> get_numbers(const TableView& view, std::string_view key,
                                       std::size_t count, Need need, Diagnostics& diag) {
  Field<std::vector<double>> field;
  const toml::node* node = locate(view, key, need, diag, field);
  if (node == nullptr) return field;
  const toml::array* array = node->as_array();
  if (array == nullptr) {
    report_type(*node, field.origin.path,
                count > 0 ? ("an array of " + std::to_string(count) + " numbers").c_str()
                          : "an array of numbers",
                diag);
    return field;
  }
  if (count > 0 && array->size() != count) {
    diag.error(place_of(*node), field.origin.path + ": expected " + std::to_string(count) +
                                    " numbers, got " + std::to_string(array->size()));
    return field;
  }
  std::vector<double> values;
  bool ok = true;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const std::optional<double> v = number_of(*array->get(i), index_path(field.origin.path, i), diag);
    ok = ok && v.has_value();
    values.push_back(v.value_or(0.0));
  }
  if (ok) field.value = std::move(values);
  return field;
}

Field<std::size_t> get_choice(const TableView& view, std::string_view key,
                              std::initializer_list<std::string_view> names, Need need,
                              Diagnostics& diag) {
  const Field<std::string> text = get_string(view, key, need, diag);
  Field<std::size_t> field;
  field.present = text.present;
  field.origin = text.origin;
  if (!text.value) return field;
  std::size_t index = 0;
  for (std::string_view name : names) {
    if (*text.value == name) {
      field.value = index;
      return field;
    }
    ++index;
  }
  std::string list;
  for (std::string_view name : names) {
    if (!list.empty()) list += ", ";
    list += '"' + std::string(name) + '"';
  }
  diag.error(field.origin.place, field.origin.path + ": must be one of " + list + ", got \"" +
                                     *text.value + '"');
  return field;
}

void report_missing(const TableView& view, std::string_view key, Diagnostics& diag,
                    std::string_view why) {
  std::string message = "missing required key '" + std::string(key) + "' " + table_name(view);
  if (!why.empty()) message += " (" + std::string(why) + ')';
  diag.error(view.place(), message);
}

void check_keys(const TableView& view, const std::vector<std::string_view>& known,
                Diagnostics& diag, const std::vector<std::string_view>& misplaced,
                std::string_view why) {
  const toml::table* table = view.own();
  if (table == nullptr) return;
  for (auto&& [key, node] : *table) {
    (void)node;
    const std::string_view name = key.str();
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string message = "unknown key '" + std::string(name) + "' " + table_name(view);
    if (std::find(misplaced.begin(), misplaced.end(), name) != misplaced.end()) {
      message += ": " + std::string(why);
    } else if (const std::string guess = closest_key(name, known); !guess.empty()) {
      message += " (did you mean '" + guess + "'?)";
    }
    diag.error(place_of(key), message);
  }
}

}  // namespace dfcov::sim::scenario_read
