#include "dfcov/agent/status_news.hpp"

namespace dfcov::agent {

namespace {

bool same_drive(const dfcov_msg_DriveStatus& a, const dfcov_msg_DriveStatus& b) {
  return a.node_id == b.node_id && a.state == b.state && a.fault_reason == b.fault_reason &&
         a.axis_error == b.axis_error;
}

}  // namespace

bool status_has_news(const dfcov_msg_AgentStatus& now, const dfcov_msg_AgentStatus& last) {
  if (now.agent_id != last.agent_id || now.mode != last.mode || now.mission_id != last.mission_id ||
      now.clock_error_us != last.clock_error_us || now.loop_overruns != last.loop_overruns ||
      now.worst_cycle_us != last.worst_cycle_us || now.faults != last.faults ||
      now.rejected_samples != last.rejected_samples || now.controller_errors != last.controller_errors ||
      now.scans_used != last.scans_used || now.drive_count != last.drive_count) {
    return true;
  }
  for (unsigned i = 0; i < now.drive_count && i < dfcov_msg_kMaxDrives; ++i) {
    if (!same_drive(now.drives[i], last.drives[i])) return true;
  }
  return false;
}

}  // namespace dfcov::agent
