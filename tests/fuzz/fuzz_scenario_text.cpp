// The scenario loader on arbitrary text, with an optional `--set` override taken from the
// input's first line ("#set KEY=VALUE"). Beyond "no crash, no exception, no undefined
// behaviour": a load either gives a scenario or at least one error, never both or neither,
// and every error is one line with a message.
#include <cstdint>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "scenario/scenario_override.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<dfcov::sim::ScenarioOverride> overrides;
  const std::string prefix = "#set ";
  if (text.compare(0, prefix.size(), prefix) == 0) {
    const std::size_t end = text.find('\n');
    const std::string spec = text.substr(prefix.size(), end == std::string::npos ? std::string::npos : end - prefix.size());
    std::string error;
    const auto parsed = dfcov::sim::parse_override(spec, error);
    if (!parsed) return 0;  // refused with a message: nothing more to load
    overrides.push_back(*parsed);
  }
  const dfcov::sim::ScenarioLoad load = dfcov::sim::load_scenario_text(text, "fuzz.toml", overrides);
  dfcov::fuzz::check(load.scenario.has_value() != !load.errors.empty(), "a load gives a scenario or errors, never both or neither");
  for (const auto& e : load.errors) {
    dfcov::fuzz::check(!e.message.empty(), "every error has a message");
    dfcov::fuzz::check(e.to_string().find('\n') == std::string::npos, "every error is one line", e.message.c_str());
  }
  return 0;
}
