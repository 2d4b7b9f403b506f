#include "dfcov/monitor/from_msg.hpp"

namespace dfcov::monitor {

static_assert(kMaxDrives == dfcov_msg_kMaxDrives, "the monitor's drives mirror AgentStatus.drives");
static_assert(kClockErrorUnknown == dfcov_msg_kClockErrorUnknown, "the monitor's unknown clock is the wire's");

PoseSample from_msg(const dfcov_msg_AgentPose& m) {
  PoseSample s;
  s.agent_id = m.agent_id;
  s.time_s = m.time_s;
  s.x_m = m.x_m;
  s.y_m = m.y_m;
  s.theta_rad = m.theta_rad;
  s.mode = m.mode;
  return s;
}

StatusSample from_msg(const dfcov_msg_AgentStatus& m) {
  StatusSample s;
  s.agent_id = m.agent_id;
  s.time_s = m.time_s;
  s.mode = m.mode;
  s.local_error = m.local_error;
  s.loop_overruns = m.loop_overruns;
  s.worst_cycle_us = m.worst_cycle_us;
  s.faults = m.faults;
  s.rejected_samples = m.rejected_samples;
  s.controller_errors = m.controller_errors;
  s.mission_id = m.mission_id;
  s.clock_error_us = m.clock_error_us;
  // The count as sent (the table refuses one beyond the array); the entries it can hold.
  s.drive_count = m.drive_count;
  for (std::size_t i = 0; i < kMaxDrives; ++i) {
    s.drives[i].node_id = m.drives[i].node_id;
    s.drives[i].state = m.drives[i].state;
    s.drives[i].fault_reason = m.drives[i].fault_reason;
    s.drives[i].axis_error = m.drives[i].axis_error;
  }
  return s;
}

}  // namespace dfcov::monitor
