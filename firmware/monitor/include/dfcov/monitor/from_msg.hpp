#pragma once
// dfcov_msg_AgentPose / dfcov_msg_AgentStatus (idl/dfcov.idl) → the monitor's plain samples.
// Bytes are copied as they are; the table judges them (robot_table.hpp is_valid).
#include "dfcov.h"
#include "dfcov/monitor/samples.hpp"

namespace dfcov::monitor {

PoseSample from_msg(const dfcov_msg_AgentPose& m);
StatusSample from_msg(const dfcov_msg_AgentStatus& m);

}  // namespace dfcov::monitor
