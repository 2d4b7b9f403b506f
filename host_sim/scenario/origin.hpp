#pragma once
// Where each value of a controller struct came from, so that a rule the controller enforces
// on the struct can be reported at the key the user wrote (or would have to write).
#include <map>
#include <string>

#include "scenario/diagnostics.hpp"

namespace dfcov::sim::scenario_read {

struct Origin {
  std::string path;        // the key as the user names it: "agents[2].limits.max_speed_mps"
  Place place;             // the value, or the enclosing table when the key was omitted
  std::string value_text;  // the value as it was read ("-1", "400 deg") or its default
  bool omitted = false;    // the key was absent and the default was used
};

// Keyed by the controller struct's field name ("sigma_x_m", "limits.max_speed_mps").
using FieldOrigins = std::map<std::string, Origin>;

}  // namespace dfcov::sim::scenario_read
