#include "scenario/override_apply.hpp"

#include <cstdlib>
#include <optional>
#include <vector>

namespace dfcov::sim::scenario_read {

namespace {

struct PathStep {
  std::string name;
  std::optional<std::size_t> index;  // `agents[2]`
};

bool is_bare_key_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

std::optional<std::vector<PathStep>> parse_path(const std::string& key, std::string& error) {
  std::vector<PathStep> steps;
  std::size_t i = 0;
  while (i <= key.size()) {
    PathStep step;
    while (i < key.size() && is_bare_key_char(key[i])) step.name += key[i++];
    if (step.name.empty()) {
      error = "'" + key + "': expected a key name at character " + std::to_string(i + 1);
      return std::nullopt;
    }
    if (i < key.size() && key[i] == '[') {
      const std::size_t close = key.find(']', i);
      const std::string digits = close == std::string::npos ? "" : key.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 6) {
        error = "'" + key + "': an index is written [0], [1], ...";
        return std::nullopt;
      }
      step.index = static_cast<std::size_t>(std::strtoul(digits.c_str(), nullptr, 10));
      i = close + 1;
    }
    steps.push_back(std::move(step));
    if (i == key.size()) break;
    if (key[i] != '.') {
      error = "'" + key + "': unexpected '" + std::string(1, key[i]) + "' at character " + std::to_string(i + 1);
      return std::nullopt;
    }
    ++i;
    if (i == key.size()) {
      error = "'" + key + "': ends with '.'";
      return std::nullopt;
    }
  }
  return steps;
}

// The value as TOML, held as the only key "v" of a table; a bare word that TOML rejects
// (`processes`) is a string.
std::optional<toml::table> parse_value(const ScenarioOverride& o, std::string& error) {
  try {
    toml::table t = toml::parse("v = " + o.value, "--set " + o.key);
    if (t.size() == 1 && t.get("v") != nullptr) return t;
  } catch (const toml::parse_error& e) {
    const char first = o.value.empty() ? '\0' : o.value.front();
    const bool looks_structured = first == '"' || first == '\'' || first == '[' || first == '{';
    if (looks_structured) {
      error = "--set " + o.key + ": the value is not TOML: " + std::string(e.description());
      return std::nullopt;
    }
    toml::table t;
    t.insert("v", o.value);
    return t;
  }
  error = "--set " + o.key + ": the value is not a single TOML value";
  return std::nullopt;
}

std::string step_name(const std::vector<PathStep>& steps, std::size_t upto) {
  std::string out;
  for (std::size_t k = 0; k <= upto; ++k) {
    if (k > 0) out += '.';
    out += steps[k].name;
    if (steps[k].index) out += '[' + std::to_string(*steps[k].index) + ']';
  }
  return out;
}

}  // namespace

std::string apply_override(toml::table& root, const ScenarioOverride& o) {
  std::string error;
  const std::optional<std::vector<PathStep>> steps = parse_path(o.key, error);
  if (!steps) return "--set " + error;
  const std::optional<toml::table> holder = parse_value(o, error);
  if (!holder) return error;
  const toml::node& value = *holder->get("v");

  toml::table* table = &root;
  for (std::size_t k = 0; k < steps->size(); ++k) {
    const PathStep& step = (*steps)[k];
    const bool last = k + 1 == steps->size();
    toml::node* node = table->get(step.name);
    if (step.index) {
      toml::array* array = node != nullptr ? node->as_array() : nullptr;
      if (array == nullptr) return "--set " + o.key + ": '" + step.name + "' is not an array to index";
      if (*step.index >= array->size()) {
        return "--set " + o.key + ": " + step.name + " has " + std::to_string(array->size()) +
               " entries (indices from 0)";
      }
      if (last) {
        value.visit([&](const auto& v) { array->replace(array->cbegin() + static_cast<std::ptrdiff_t>(*step.index), v); });
        return {};
      }
      table = (*array)[*step.index].as_table();
      if (table == nullptr) return "--set " + o.key + ": " + step_name(*steps, k) + " is not a table";
      continue;
    }
    if (last) {
      value.visit([&](const auto& v) { table->insert_or_assign(step.name, v); });
      return {};
    }
    if (node == nullptr) {
      table = table->insert_or_assign(step.name, toml::table{}).first->second.as_table();
    } else {
      table = node->as_table();
      if (table == nullptr) return "--set " + o.key + ": " + step_name(*steps, k) + " is a value, not a table";
    }
  }
  return {};
}

}  // namespace dfcov::sim::scenario_read
