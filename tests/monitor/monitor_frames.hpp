#pragma once
// dfmonitor's terminal output read back: frames (cursor home … clear below), their text with
// the escape sequences and carriage returns removed, and the robot lines split into columns
// (firmware/monitor/include/dfcov/monitor/frame_format.hpp).
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace dfcov::test {

struct MonitorRow {
  int id = -1;
  std::string state;  // "live" or "SILENT"
  std::string mode;
  std::vector<std::string> columns;  // every column, as text
  double number(std::size_t column) const {
    if (column >= columns.size()) return std::nan("");
    char* end = nullptr;
    const double v = std::strtod(columns[column].c_str(), &end);
    return end != nullptr && *end == '\0' && end != columns[column].c_str() ? v : std::nan("");
  }
};

// Column indices of a robot line.
enum MonitorColumn : std::size_t {
  kColId = 0, kColState, kColMode, kColX, kColY, kColTheta, kColSpeed, kColXi, kColAge,
  kColOverruns, kColWorstCycle, kColRejected, kColBad, kColMission, kColClock, kColFaults, kColDrives, kMonitorColumns
};

struct MonitorFrame {
  std::string header;
  std::map<int, MonitorRow> robots;
};

// Text without CSI escape sequences (ESC [ … final byte) and without carriage returns.
inline std::string strip_terminal_codes(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] == '\x1b' && i + 1 < raw.size() && raw[i + 1] == '[') {
      i += 2;
      while (i < raw.size() && !(raw[i] >= '@' && raw[i] <= '~')) ++i;
      continue;
    }
    if (raw[i] != '\r') out += raw[i];
  }
  return out;
}

inline MonitorFrame parse_frame(const std::string& text) {
  MonitorFrame frame;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("dfmonitor", 0) == 0) {
      frame.header = line;
      continue;
    }
    std::istringstream in(line);
    MonitorRow row;
    std::string token;
    while (in >> token) row.columns.push_back(token);
    if (row.columns.size() != kMonitorColumns) continue;  // the column names, or a broken line
    char* end = nullptr;
    const long id = std::strtol(row.columns[kColId].c_str(), &end, 10);
    if (end == nullptr || *end != '\0') continue;
    row.id = static_cast<int>(id);
    row.state = row.columns[kColState];
    row.mode = row.columns[kColMode];
    frame.robots[row.id] = row;
  }
  return frame;
}

// Every complete frame of a terminal output from offset `from` on: from a cursor-home to the next
// clear-below. `from` is moved past the last complete frame, so the next call reads only new ones.
inline std::vector<MonitorFrame> terminal_frames(const std::string& raw, std::size_t& from) {
  std::vector<MonitorFrame> frames;
  const std::string home = "\x1b[H";
  const std::string clear_below = "\x1b[J";
  std::size_t at = raw.find(home, from);
  while (at != std::string::npos) {
    const std::size_t end = raw.find(clear_below, at);
    if (end == std::string::npos) break;
    frames.push_back(parse_frame(strip_terminal_codes(raw.substr(at + home.size(), end - at - home.size()))));
    from = end + clear_below.size();
    at = raw.find(home, from);
  }
  return frames;
}

}  // namespace dfcov::test
