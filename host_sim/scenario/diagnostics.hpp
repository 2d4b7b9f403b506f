#pragma once
// Collects the problems of one scenario load. Readers keep going after a problem, so a user
// sees every mistake of a file in one run; the list is put into file order at the end.
#include <cstddef>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace dfcov::sim::scenario_read {

// A place in a text file, 1-based; 0 means unknown (a missing table has no line).
struct Place {
  int line = 0;
  int column = 0;
};

class Diagnostics {
 public:
  explicit Diagnostics(std::string scenario_file) : scenario_file_(std::move(scenario_file)) {}

  const std::string& scenario_file() const { return scenario_file_; }

  // A problem in the scenario file itself.
  void error(Place where, std::string message);
  // A problem in another file the scenario refers to (a raster CSV). It is listed in the
  // order of `anchor`, the place in the scenario file that names that file.
  void error_in(const std::string& file, Place where, Place anchor, std::string message);

  // How many problems were reported so far (duplicates included): readers compare counts to
  // learn whether their part was clean.
  std::size_t count() const { return entries_.size(); }

  // Every problem once, in file order (problems without a place first).
  std::vector<ScenarioError> sorted() const;

 private:
  struct Entry {
    ScenarioError error;
    Place anchor;
    std::size_t sequence = 0;
  };
  std::string scenario_file_;
  std::vector<Entry> entries_;
};

}  // namespace dfcov::sim::scenario_read
