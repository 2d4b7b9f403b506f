#pragma once
// Words for the numbers AgentStatus and AgentPose carry, one token each (no spaces), so a line
// of dfmonitor splits into its columns on white space.
#include <cstdint>
#include <string>

#include "dfcov/monitor/samples.hpp"

namespace dfcov::monitor {

// switching_policy.hpp Mode: "coverage", "stopped", "waypoint", "idle"; "mode?N" otherwise.
std::string mode_name(std::uint8_t mode);

// agent/fault_bits.hpp: the set bits by name, comma-separated ("no_mission,estop"); a bit without
// a name as "bitN"; "-" when none is set.
std::string fault_names(std::uint32_t faults);

// One drive: "<node>:<state>", with "/<reason>" when faulted and "/0x<bits>" when the drive
// reported error bits: "1:run", "2:FAULT/drive_silent", "3:FAULT/drive_error/0x02000000".
std::string drive_text(const DriveSample& drive);
// Every drive of a status, space-free and comma-separated; "-" without drives (ideal actuation).
std::string drives_text(const StatusSample& status);

}  // namespace dfcov::monitor
