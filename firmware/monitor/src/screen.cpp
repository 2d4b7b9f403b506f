#include "dfcov/monitor/screen.hpp"

namespace dfcov::monitor {

namespace {

constexpr const char* kClearScreen = "\x1b[2J";
constexpr const char* kHideCursor = "\x1b[?25l";
constexpr const char* kShowCursor = "\x1b[?25h";
constexpr const char* kHome = "\x1b[H";
constexpr const char* kClearLineEnd = "\x1b[K";
constexpr const char* kClearBelow = "\x1b[J";

}  // namespace

std::string render(const std::vector<std::string>& lines, const ScreenMode& mode, bool first) {
  std::string out;
  if (!mode.ansi) {
    for (const std::string& line : lines) out += line + "\n";
    return out + "\n";
  }
  if (first) out += std::string(kClearScreen) + kHideCursor;
  out += kHome;
  // One row stays free: the newline after the last line must not scroll the screen.
  const std::size_t room = mode.rows > 1 ? mode.rows - 1 : lines.size();
  const std::size_t shown = lines.size() <= room ? lines.size() : room - 1;
  const auto put = [&](const std::string& line) {
    out += mode.columns > 0 && line.size() > mode.columns ? line.substr(0, mode.columns) : line;
    out += std::string(kClearLineEnd) + "\n";
  };
  for (std::size_t i = 0; i < shown; ++i) put(lines[i]);
  if (shown < lines.size()) put("... " + std::to_string(lines.size() - shown) + " more lines (a taller terminal, or --plain)");
  return out + kClearBelow;
}

std::string render_end(const ScreenMode& mode) { return mode.ansi ? std::string(kShowCursor) : std::string(); }

}  // namespace dfcov::monitor
