#pragma once
// Numbers as they appear in messages: short, but precise enough to compare with the file.
#include <string>

namespace dfcov::sim::scenario_read {

std::string format_number(double value);

// For an upper limit the user may copy into the file: the number as format_number writes it
// when that text does not exceed `limit`, else "just under <it>", since the rounded text
// would itself be rejected.
std::string format_upper_limit(double limit);

}  // namespace dfcov::sim::scenario_read
