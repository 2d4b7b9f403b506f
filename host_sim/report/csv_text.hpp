#pragma once
// How the simulator's CSV files spell their cells, in one place: fixed number formatting (so
// two runs of one scenario give byte-identical files), NaN as an empty cell where a value does
// not exist, and RFC 4180 quoting for free text.
#include <cmath>
#include <cstdio>
#include <string>

namespace dfcov::sim {

inline std::string csv_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

// A value that may not exist (no estimate, a run that failed): empty when NaN.
inline std::string csv_cell(double v) { return std::isnan(v) ? std::string() : csv_number(v); }

inline std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

}  // namespace dfcov::sim
