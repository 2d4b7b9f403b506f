#pragma once
// Assertions on scenario loads that print every error on failure: a load is valid, or some
// error holds a text at exactly file:line:column. Include after "scenario/scenario.hpp" and
// CMocka (dfcov_test.hpp).
#include <cmath>
#include <string>

#include "scenario/scenario.hpp"

namespace dfcov::test {

inline void print_scenario_errors(const sim::ScenarioLoad& load) {
  for (const sim::ScenarioError& e : load.errors) print_message("  %s\n", e.to_string().c_str());
}

inline void check_scenario_valid(const sim::ScenarioLoad& load, const char* file, int line) {
  if (load.errors.empty() && load.scenario.has_value()) return;
  print_message("expected a valid scenario, got %zu error(s):\n", load.errors.size());
  print_scenario_errors(load);
  _fail(file, line);
}

// Some error's message contains `needle`, and that error is at file:line:column exactly.
inline void check_scenario_error(const sim::ScenarioLoad& load, const std::string& file, int line, int column,
                                 const std::string& needle, const char* src_file, int src_line) {
  for (const sim::ScenarioError& e : load.errors) {
    if (e.message.find(needle) == std::string::npos) continue;
    if (e.file == file && e.line == line && e.column == column && !load.scenario) return;
    print_message("error \"%s\" is at %s:%d:%d, expected %s:%d:%d%s\n", needle.c_str(), e.file.c_str(), e.line,
                  e.column, file.c_str(), line, column, load.scenario ? " (and a scenario was returned)" : "");
    print_scenario_errors(load);
    _fail(src_file, src_line);
    return;
  }
  print_message("no error contains \"%s\"; the errors are:\n", needle.c_str());
  print_scenario_errors(load);
  _fail(src_file, src_line);
}

inline void check_scenario_error_count(const sim::ScenarioLoad& load, std::size_t expected, const char* file,
                                       int line) {
  if (load.errors.size() == expected) return;
  print_message("expected %zu error(s), got %zu:\n", expected, load.errors.size());
  print_scenario_errors(load);
  _fail(file, line);
}

}  // namespace dfcov::test

#define assert_scenario_valid(load) dfcov::test::check_scenario_valid((load), __FILE__, __LINE__)
#define assert_scenario_error(load, file, line, column, needle) \
  dfcov::test::check_scenario_error((load), (file), (line), (column), (needle), __FILE__, __LINE__)
#define assert_scenario_error_count(load, n) dfcov::test::check_scenario_error_count((load), (n), __FILE__, __LINE__)
