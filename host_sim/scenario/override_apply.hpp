#pragma once
// Puts `--set` values into a parsed scenario (internal to the loader: it speaks toml++).
#include <string>
#include <toml++/toml.h>

#include "scenario/scenario_override.hpp"

namespace dfcov::sim::scenario_read {

// Empty on success, else why the override cannot be placed (a path through a value, an index
// past an array's end, a value that is not TOML). Whether the key means anything is for the
// loader to say, with its usual messages, once the value is in place.
std::string apply_override(toml::table& root, const ScenarioOverride& o);

}  // namespace dfcov::sim::scenario_read
