#pragma once
// How a logged time is spelt in the names of a run's files ("0016.00s"): zero-padded, so the
// files of one kind sort by time. One place, because the pictures, the grids and the report
// name the same files.
#include <cstdio>
#include <string>

namespace dfcov::sim {

inline std::string time_tag(double t_s) {
  char text[32];
  std::snprintf(text, sizeof text, "%07.2fs", t_s);
  return text;
}

}  // namespace dfcov::sim
