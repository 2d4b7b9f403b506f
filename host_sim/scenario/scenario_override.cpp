#include "scenario/scenario_override.hpp"

namespace dfcov::sim {

namespace {

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Splits at the first '=' into a non-empty key and the rest.
bool split_assignment(std::string_view text, std::string& key, std::string_view& rest, std::string& error) {
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos) {
    error = "'" + std::string(text) + "': expected KEY=VALUE";
    return false;
  }
  key = std::string(trimmed(text.substr(0, eq)));
  rest = trimmed(text.substr(eq + 1));
  if (key.empty()) {
    error = "'" + std::string(text) + "': the key before '=' is empty";
    return false;
  }
  if (rest.empty()) {
    error = "'" + std::string(text) + "': no value after '='";
    return false;
  }
  return true;
}

}  // namespace

std::optional<ScenarioOverride> parse_override(std::string_view text, std::string& error) {
  ScenarioOverride o;
  std::string_view value;
  if (!split_assignment(text, o.key, value, error)) return std::nullopt;
  o.value = std::string(value);
  return o;
}

std::optional<SweepAxis> parse_sweep_axis(std::string_view text, std::string& error) {
  SweepAxis axis;
  std::string_view values;
  if (!split_assignment(text, axis.key, values, error)) return std::nullopt;
  int depth = 0;
  char quote = 0;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= values.size(); ++i) {
    const char c = i < values.size() ? values[i] : ',';
    if (quote != 0) {
      if (c == quote && (quote == '\'' || i == 0 || values[i - 1] != '\\')) quote = 0;
      if (i < values.size()) continue;
    } else if (c == '"' || c == '\'') {
      quote = c;
      continue;
    } else if (c == '[' || c == '{') {
      ++depth;
      continue;
    } else if (c == ']' || c == '}') {
      --depth;
      continue;
    }
    if (c != ',' || (depth > 0 && i < values.size())) continue;
    const std::string_view one = trimmed(values.substr(start, i - start));
    if (one.empty()) {
      error = "'" + std::string(text) + "': an empty value in the list";
      return std::nullopt;
    }
    axis.values.emplace_back(one);
    start = i + 1;
  }
  if (quote != 0 || depth != 0) {
    error = "'" + std::string(text) + "': unbalanced quotes or brackets";
    return std::nullopt;
  }
  return axis;
}

std::vector<std::vector<ScenarioOverride>> sweep_combinations(const std::vector<SweepAxis>& axes) {
  std::vector<std::vector<ScenarioOverride>> out(1);
  for (const SweepAxis& axis : axes) {
    std::vector<std::vector<ScenarioOverride>> next;
    next.reserve(out.size() * axis.values.size());
    for (const auto& partial : out) {
      for (const std::string& value : axis.values) {
        next.push_back(partial);
        next.back().push_back({axis.key, value});
      }
    }
    out = std::move(next);
  }
  return out;
}

std::string overrides_text(const std::vector<ScenarioOverride>& overrides) {
  std::string out;
  for (const ScenarioOverride& o : overrides) {
    if (!out.empty()) out += ' ';
    out += "--set " + o.key + '=' + o.value;
  }
  return out;
}

}  // namespace dfcov::sim
