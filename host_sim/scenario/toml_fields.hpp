#pragma once
// Typed reading of single keys. Each reader reports a wrong type, a NaN/inf or a missing
// required key at the right place and returns no value, so its caller simply goes on.
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scenario/number_text.hpp"
#include "scenario/origin.hpp"
#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

enum class Need { optional, required };

template <typename T>
struct Field {
  std::optional<T> value;  // set when the key is present and well-typed
  bool present = false;    // found in some layer, well-typed or not
  Origin origin;           // value_text is left for store() to fill
};

Field<double> get_number(const TableView& view, std::string_view key, Need need, Diagnostics& diag);
Field<std::int64_t> get_integer(const TableView& view, std::string_view key, Need need,
                                Diagnostics& diag);
Field<std::string> get_string(const TableView& view, std::string_view key, Need need,
                              Diagnostics& diag);
Field<bool> get_bool(const TableView& view, std::string_view key, Need need, Diagnostics& diag);
// An array of numbers; `count` > 0 demands exactly that many.
Field<std::vector<double>> get_numbers(const TableView& view, std::string_view key,
                                       std::size_t count, Need need, Diagnostics& diag);

// A bare node (an array element) as a finite number; `path` names it.
std::optional<double> number_of(const toml::node& node, const std::string& path, Diagnostics& diag);

// A string that must be one of `names`; returns the index of the one given.
Field<std::size_t> get_choice(const TableView& view, std::string_view key,
                              std::initializer_list<std::string_view> names, Need need,
                              Diagnostics& diag);

// Reports the missing key `key` of `view` at the view's place.
void report_missing(const TableView& view, std::string_view key, Diagnostics& diag,
                    std::string_view why = {});

// The node of `key` and its origin in `field` (for readers of their own shapes, as
// point_list.hpp); reports a missing required key and returns nullptr.
template <typename T>
const toml::node* locate(const TableView& view, std::string_view key, Need need, Diagnostics& diag,
                         Field<T>& field) {
  const TableView::Found found = view.find(key);
  field.origin.path = found.path;
  if (found.node == nullptr) {
    field.origin.place = view.place();
    field.origin.omitted = true;
    if (need == Need::required) report_missing(view, key, diag);
    return nullptr;
  }
  field.present = true;
  field.origin.place = place_of(*found.node);
  return found.node;
}

// Reports every key of the view's own table that is not in `known`. A key listed in
// `misplaced` is known elsewhere, so it gets `why` ("is not used when kind = ...") instead of
// a typo suggestion.
void check_keys(const TableView& view, const std::vector<std::string_view>& known,
                Diagnostics& diag, const std::vector<std::string_view>& misplaced = {},
                std::string_view why = {});

// Copies a read value into the controller struct (a default stays when the key was absent or
// bad) and records where it came from under `field`.
template <typename T, typename U>
void store(const Field<T>& field, U& target, FieldOrigins& origins, const std::string& name) {
  if (field.value) target = static_cast<U>(*field.value);
  Origin origin = field.origin;
  origin.value_text = format_number(static_cast<double>(target));
  origins[name] = origin;
}

}  // namespace dfcov::sim::scenario_read
