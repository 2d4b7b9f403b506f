#pragma once
// How a frame reaches the output. On a terminal each refresh redraws in place (cursor home,
// every line cleared to its end, the rest of the screen cleared) with lines cut to the
// terminal's width, so a line never wraps into the next robot's, and to its height (the last
// line then says how many were left out), so the screen never scrolls away from the cursor's
// home. Plain (--plain, or an output
// that is not a terminal): one block per refresh, a blank line after it, nothing but text, for
// logs and tests.
#include <cstddef>
#include <string>
#include <vector>

namespace dfcov::monitor {

struct ScreenMode {
  bool ansi = false;
  std::size_t columns = 0;  // the terminal's width; 0 = unknown, lines are not cut
  std::size_t rows = 0;     // the terminal's height; 0 = unknown, every line is drawn
};

// The bytes of one refresh; `first` clears the screen and hides the cursor (ANSI only).
std::string render(const std::vector<std::string>& lines, const ScreenMode& mode, bool first);
// What to write when the monitor ends: the cursor shown again (ANSI), nothing otherwise.
std::string render_end(const ScreenMode& mode);

}  // namespace dfcov::monitor
