#pragma once
// When a robot counts as silent: nothing heard from it (pose or status) for longer than the
// operator's threshold, on the monitor's own clock. The agents' stamps cannot tell: a lockstep
// run's simulated time stops with the simulator, and a dead robot sends no stamp at all.
#include "dfcov/monitor/robot_table.hpp"

namespace dfcov::monitor {

inline double age_s(const RobotRow& row, double now_s) { return now_s - row.last_heard_s; }

inline bool is_silent(const RobotRow& row, double now_s, double silent_after_s) {
  return age_s(row, now_s) > silent_after_s;
}

}  // namespace dfcov::monitor
