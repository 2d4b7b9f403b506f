#pragma once
// Fixed-width columns. A number that would not fit its column is written in exponent form
// rather than pushing the rest of the line out of place, and every field begins with a space,
// so a line always splits into its columns on white space whatever the values.
#include <cstdint>
#include <string>

namespace dfcov::monitor {

// " " + value right-aligned in `width`, `decimals` after the point; NaN (unknown) is "-".
std::string number_field(double value, int width, int decimals);
// " " + value right-aligned in `width` with `significant` digits (%g): for ξ, whose scale
// depends on the task; NaN is "-".
std::string general_field(double value, int width, int significant);
// " " + a count right-aligned in `width`.
std::string count_field(std::uint64_t count, int width);
// " " + text left-aligned in `width` (longer text is kept whole).
std::string text_field(const std::string& text, int width);
// " " + text right-aligned in `width`.
std::string right_field(const std::string& text, int width);

}  // namespace dfcov::monitor
