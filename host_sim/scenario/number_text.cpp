#include "scenario/number_text.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace dfcov::sim::scenario_read {

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0.0 ? "inf" : "-inf";
  // Ten significant digits: 0.1 stays "0.1", yet two values that differ visibly in the file
  // do not print the same.
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

std::string format_upper_limit(double limit) {
  const std::string text = format_number(limit);
  if (!std::isfinite(limit) || std::strtod(text.c_str(), nullptr) <= limit) return text;
  return "just under " + text;
}

}  // namespace dfcov::sim::scenario_read
