#pragma once
// Loading shipped scenarios and reading run logs, for the scenario tests.
#include <cstdio>
#include <string>

#include "runner/in_process_runner.hpp"
#include "scenario/scenario.hpp"

namespace dfcov::test {

inline sim::Scenario load_shipped(const std::string& file_name) {
  const std::string path = std::string(DFCOV_SCENARIO_DIR) + "/" + file_name;
  sim::ScenarioLoad load = sim::load_scenario_file(path);
  for (const auto& e : load.errors) std::fprintf(stderr, "%s\n", e.to_string().c_str());
  if (!load.scenario) {
    std::fprintf(stderr, "cannot load %s\n", path.c_str());
    std::abort();
  }
  return *load.scenario;
}

inline sim::RunLog run_or_die(const sim::Scenario& scenario) {
  sim::InProcessResult result = sim::run_in_process(scenario);
  if (!result.error.empty()) {
    std::fprintf(stderr, "%s: %s\n", scenario.name.c_str(), result.error.c_str());
    std::abort();
  }
  return result.log;
}

}  // namespace dfcov::test
