#pragma once
// The motor axes of a robot's base as AgentStatus carries them (idl/dfcov.idl DriveStatus), so
// an operator (dfmonitor) sees each drive's state and error without a CAN bus of their own.
#include "dfcov.h"
#include "dfcov/drive/robot_base.hpp"

namespace dfcov::agent {

// Sets status.drive_count and status.drives from the base's axes, in wheel order. A base that is
// not configured (ideal actuation: no drives) gives drive_count 0 and leaves the entries zero.
// Run phase: copies only.
void fill_drive_status(const drive::RobotBase& base, dfcov_msg_AgentStatus& status);

}  // namespace dfcov::agent
