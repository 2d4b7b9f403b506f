#include "dfcov/agent/drive_status.hpp"

namespace dfcov::agent {

static_assert(drive::kMaxAxes == dfcov_msg_kMaxDrives, "AgentStatus.drives must hold every axis of a base");

void fill_drive_status(const drive::RobotBase& base, dfcov_msg_AgentStatus& status) {
  status.drive_count = 0;
  if (!base.configured()) return;
  const Span<const std::uint8_t> nodes = base.node_ids();
  for (std::size_t i = 0; i < base.axis_count() && i < drive::kMaxAxes; ++i) {
    const drive::AxisDriver& axis = base.axis(i);
    dfcov_msg_DriveStatus& out = status.drives[i];
    out.node_id = nodes[i];
    out.state = static_cast<std::uint8_t>(axis.state());
    out.fault_reason = static_cast<std::uint8_t>(axis.fault_reason());
    out.axis_error = axis.fault_axis_error();
    status.drive_count = static_cast<std::uint8_t>(i + 1);
  }
}

}  // namespace dfcov::agent
