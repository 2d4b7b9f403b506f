#pragma once
// "Did you mean ...?" for unknown keys: most unknown keys are typos of a known one.
#include <string>
#include <string_view>
#include <vector>

namespace dfcov::sim::scenario_read {

// A known key that `typo` is the start of, else the one closest by edit distance, or "" when
// none is close enough to be a plausible typo.
std::string closest_key(std::string_view typo, const std::vector<std::string_view>& known);

}  // namespace dfcov::sim::scenario_read
