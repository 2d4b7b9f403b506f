#pragma once
// The text of one refresh: a header line (domain, how many robots, how many silent, what the
// table could not hold), the column names, then one line per robot in id order:
//   dfmonitor domain 0: 3 robots, 1 silent
//       id state  mode           x_m       y_m theta_deg speed_mps           xi   age_s ...
//        1 live   coverage      4.15      7.94      17.2      1.00       318.52    0.05 ...
//        2 SILENT stopped       9.50      1.25     -68.8         -         51.2    2.45 ...
// and after age_s: overruns, worst_us (longest tick), rejected, bad (samples the table refused), mission,
// clock_ms (the clock's error bound), faults, drives.
// `state` is "live" or "SILENT" (nothing heard for longer than silent_after_s); `-` is a value
// not known yet (no pose or no status heard) or nothing to report. Plain ASCII: a log or a test
// reads it as well as a terminal (docs/monitor.md).
#include <cstdint>
#include <string>
#include <vector>

#include "dfcov/monitor/robot_table.hpp"

namespace dfcov::monitor {

struct FrameContext {
  std::uint32_t domain_id = 0;
  double now_s = 0.0;           // the monitor's clock, as RobotRow::last_heard_s
  double silent_after_s = 1.0;
  std::uint64_t samples_dropped = 0;  // lost before the table saw them (the link's full inboxes)
};

std::string header_line(const RobotTable& table, const FrameContext& context);
std::string column_line();
std::string robot_line(const RobotRow& row, const FrameContext& context);
// header_line, column_line, then robot_line of every row.
std::vector<std::string> frame_lines(const RobotTable& table, const FrameContext& context);

}  // namespace dfcov::monitor
