#pragma once
// A parameter table row's range as a message words it: "> 0", "≥ 1", "in (0, 1000000]". The
// rows are the controller's (kAdfRealFields, kConnectivityRealFields): a min, a max and
// whether the min itself is excluded.
#include <string>

#include "scenario/number_text.hpp"

namespace dfcov::sim::scenario_read {

// A max at or above `unbounded` is no bound; `scale` converts the row's unit into the file's
// (180/π for an angle the file gives in degrees).
template <typename Row>
std::string range_of(const Row& row, double unbounded, double scale = 1.0) {
  if (row.max >= unbounded) return std::string(row.min_open ? "> " : "≥ ") + format_number(row.min * scale);
  return std::string("in ") + (row.min_open ? "(" : "[") + format_number(row.min * scale) + ", " +
         format_number(row.max * scale) + "]";
}

}  // namespace dfcov::sim::scenario_read
