#pragma once
// dfcov_msg_* (idl/dfcov.idl) ↔ the controller's and the neighbour table's plain structs.
// Bytes are copied as they are; meaning (finite, in range) is checked by whoever uses them.
#include <cstring>

#include "dfcov.h"
#include "dfcov/agent/neighbour_table.hpp"
#include "dfcov/controller/agent_controller.hpp"

namespace dfcov::agent {

ctrl::AdfParams from_msg(const dfcov_msg_AdfParams& m);
dfcov_msg_AdfParams to_msg(const ctrl::AdfParams& a);

NeighbourDescriptor from_msg(const dfcov_msg_AgentDescriptor& m);
dfcov_msg_AgentDescriptor descriptor_msg(const ctrl::AgentConfig& config);

NeighbourPose from_msg(const dfcov_msg_AgentPose& m);

ctrl::CoverageSample from_msg(const dfcov_msg_CoverageSample& m);
dfcov_msg_CoverageSample to_msg(const ctrl::CoverageSample& s);

// Fills `out` in place (a tile is 0.5 KiB: no temporaries on the loop's stack).
void from_msg(const dfcov_msg_CoverageTile& m, ctrl::CoverageTile& out);
void to_msg(const ctrl::CoverageTile& t, dfcov_msg_CoverageTile& out);

ctrl::WaypointClaim from_msg(const dfcov_msg_WaypointClaim& m);
dfcov_msg_WaypointClaim to_msg(const ctrl::WaypointClaim& c);

Pose from_msg(const dfcov_msg_MocapPose& m);

// An IDL boolean as it arrived: any byte but 0 is true. Reading a bool whose byte is neither 0
// nor 1 is undefined behaviour, and nothing promises the wire holds only those two (found by
// fuzz_dds_samples).
inline bool wire_bool(const bool& value) {
  unsigned char byte = 0;
  std::memcpy(&byte, &value, 1);
  return byte != 0;
}

// True when every double of the message is finite.
bool all_finite(const dfcov_msg_CoverageSample& m);
bool all_finite(const dfcov_msg_CoverageTile& m);
bool all_finite(const dfcov_msg_WaypointClaim& m);
bool all_finite(const dfcov_msg_MocapPose& m);

}  // namespace dfcov::agent
