#pragma once
// Scenarios into Python: the loader of dfsim (scenario/scenario.hpp) with its `--set`
// overrides, and its errors raised as dfcov.ScenarioError. Nothing here reads TOML or checks a
// key: that is the loader's, so a file behaves in Python exactly as under `dfsim check`.
#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace dfcov::python {

// Thrown when the loader refuses a scenario (or an override is not KEY=VALUE); module.cpp
// turns it into dfcov.ScenarioError, whose message is what() and whose `errors` attribute is
// one (file, line, column, message) tuple per problem (line and column 0 when unknown).
class ScenarioLoadFailed : public std::runtime_error {
 public:
  explicit ScenarioLoadFailed(std::vector<sim::ScenarioError> errors);
  const std::vector<sim::ScenarioError>& errors() const { return errors_; }

 private:
  std::vector<sim::ScenarioError> errors_;
};

// `overrides` is None, a dict {KEY: value} or an iterable of "KEY=VALUE" texts. A dict's str
// value is TOML text exactly as after `--set KEY=`; bool, int, float and lists of them are
// spelt as TOML. Order is kept (a dict's insertion order), as `--set` keeps the command line's.
std::vector<sim::ScenarioOverride> overrides_from_python(const pybind11::handle& overrides);

sim::Scenario load_file(const std::string& path, const pybind11::handle& overrides);
sim::Scenario load_text(const std::string& text, const std::string& source_name,
                        const pybind11::handle& overrides);

}  // namespace dfcov::python
