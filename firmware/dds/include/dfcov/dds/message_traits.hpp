#pragma once
// Which topic each message type travels on, how deep its mailboxes are, and who it is for.
//
// Depths: a topic whose writer has one instance (its own agent) gets a latest-value-wins
// outbox of 1; topics written in bursts (tiles, samples, the launcher's many instances) get a
// small ring. Inboxes hold what arrives between two loop ticks from a full team
// (kMaxNeighbours = 32) with room to spare; beyond that the oldest is dropped and counted.
#include <cstddef>
#include <cstdint>

#include "dfcov.h"
#include "dfcov/dds/topics.hpp"

namespace dfcov::dds {

enum class Addressing : std::uint8_t {
  own = 0,     // keyed by the writing agent: a link writes only its own id
  sensor = 1,  // keyed by the agent it is about: a link reads only its own id (by default)
  any = 2,     // launcher/simulator data for everybody
};

template <typename T>
struct MessageTraits;  // undefined: not a dfcov message

#define DFCOV_DDS_MESSAGE(Type, TopicId, Address, IdMember, Outbox, Inbox)          \
  template <>                                                                        \
  struct MessageTraits<Type> {                                                       \
    static constexpr Topic kTopic = Topic::TopicId;                                  \
    static constexpr Addressing kAddressing = Addressing::Address;                   \
    static constexpr std::size_t kOutboxDepth = Outbox;                              \
    static constexpr std::size_t kInboxDepth = Inbox;                                \
    static const dds_topic_descriptor_t* descriptor() { return &Type##_desc; }       \
    static std::uint32_t id(const Type& m) { return static_cast<std::uint32_t>(m.IdMember); } \
  };

DFCOV_DDS_MESSAGE(dfcov_msg_AgentPose, agent_pose, own, agent_id, 1, 64)
DFCOV_DDS_MESSAGE(dfcov_msg_AgentDescriptor, agent_descriptor, own, agent_id, 1, 40)
DFCOV_DDS_MESSAGE(dfcov_msg_AgentStatus, agent_status, own, agent_id, 1, 40)
DFCOV_DDS_MESSAGE(dfcov_msg_CoverageSample, coverage_sample, own, source_id, 4, 128)
DFCOV_DDS_MESSAGE(dfcov_msg_CoverageTile, coverage_tile, own, source_id, 16, 256)
DFCOV_DDS_MESSAGE(dfcov_msg_WaypointClaim, waypoint_claim, own, source_id, 1, 64)
DFCOV_DDS_MESSAGE(dfcov_msg_StepDone, step_done, own, agent_id, 1, 64)
DFCOV_DDS_MESSAGE(dfcov_msg_Mission, mission, any, mission_id, 2, 4)
DFCOV_DDS_MESSAGE(dfcov_msg_DensityTile, density_tile, any, mission_id, 32, 256)
DFCOV_DDS_MESSAGE(dfcov_msg_SimClock, sim_clock, any, step, 1, 4)
DFCOV_DDS_MESSAGE(dfcov_msg_MocapPose, mocap_pose, sensor, agent_id, 8, 4)
DFCOV_DDS_MESSAGE(dfcov_msg_ProximityScan, proximity_scan, sensor, agent_id, 8, 4)
DFCOV_DDS_MESSAGE(dfcov_msg_ConnectivityState, connectivity_state, own, source_id, 1, 64)
DFCOV_DDS_MESSAGE(dfcov_msg_EStop, estop, any, target_id, 4, 8)

#undef DFCOV_DDS_MESSAGE

// Structural integrity only (a count that would index past its array); the meaning of the
// values (finite, in range) is the agent's to check.
template <typename T>
bool counts_fit(const T& /*message*/) { return true; }
template <>
inline bool counts_fit(const dfcov_msg_ProximityScan& m) { return m.count <= dfcov_msg_kMaxProximityRays; }
template <>
inline bool counts_fit(const dfcov_msg_Mission& m) { return m.target_count <= dfcov_msg_kMaxTargets; }

}  // namespace dfcov::dds
