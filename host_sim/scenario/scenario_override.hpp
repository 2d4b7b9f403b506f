#pragma once
// Command-line changes to a scenario (`--set KEY=VALUE`), applied to the parsed file before
// it is read, so every override meets exactly the checks a value written in the file meets.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dfcov::sim {

// KEY is a dotted path into the file: `task.decay_rate_per_s`, `defaults.gains.coverage`,
// `agents[2].leader` (arrays of tables are indexed from 0). VALUE is a TOML value (`0.5`,
// `true`, `"text"`, `[1.0, 2.0]`); a bare word that is not one is taken as a string.
struct ScenarioOverride {
  std::string key;
  std::string value;  // TOML text
};

// "KEY=VALUE" → the override, or nothing with `error` set.
std::optional<ScenarioOverride> parse_override(std::string_view text, std::string& error);

// One axis of a sweep, "KEY=V1,V2,...": commas inside brackets, braces or quotes do not split.
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;  // TOML texts, at least one
};
std::optional<SweepAxis> parse_sweep_axis(std::string_view text, std::string& error);

// Every combination of the axes' values (the first axis varies slowest), as override lists.
std::vector<std::vector<ScenarioOverride>> sweep_combinations(const std::vector<SweepAxis>& axes);

// `--set a=1 --set b=x` as written on a command line, for logs and file headers.
std::string overrides_text(const std::vector<ScenarioOverride>& overrides);

}  // namespace dfcov::sim
