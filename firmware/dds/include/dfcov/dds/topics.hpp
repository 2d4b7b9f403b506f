#pragma once
// The DDS topics of dfcov, one per message type of idl/dfcov.idl, and the masks a DdsLink
// takes to say which of them it writes and which it reads. QoS of each: docs/dds.md.
#include <cstddef>
#include <cstdint>

namespace dfcov::dds {

enum class Topic : std::uint8_t {
  agent_pose = 0,
  agent_descriptor,
  agent_status,
  coverage_sample,
  coverage_tile,
  waypoint_claim,
  step_done,
  mission,
  density_tile,
  sim_clock,
  mocap_pose,
  proximity_scan,
  connectivity_state,
  estop,
};
inline constexpr std::size_t kTopicCount = 14;

using TopicMask = std::uint32_t;
constexpr TopicMask topic_bit(Topic topic) { return TopicMask{1} << static_cast<unsigned>(topic); }
constexpr TopicMask topic_mask() { return 0; }
template <typename... Rest>
constexpr TopicMask topic_mask(Topic first, Rest... rest) {
  return topic_bit(first) | topic_mask(rest...);
}
constexpr bool has_topic(TopicMask mask, Topic topic) { return (mask & topic_bit(topic)) != 0; }

// What an agent writes and reads in a deployment (the simulator and launcher write the rest).
inline constexpr TopicMask kAgentPublishes =
    topic_mask(Topic::agent_pose, Topic::agent_descriptor, Topic::agent_status, Topic::coverage_sample,
               Topic::coverage_tile, Topic::waypoint_claim, Topic::step_done, Topic::connectivity_state);
inline constexpr TopicMask kAgentSubscribes =
    topic_mask(Topic::agent_pose, Topic::agent_descriptor, Topic::coverage_sample, Topic::coverage_tile,
               Topic::waypoint_claim, Topic::mission, Topic::density_tile, Topic::sim_clock,
               Topic::mocap_pose, Topic::proximity_scan, Topic::connectivity_state, Topic::estop);

// DDS topic name ("dfcov/AgentPose", ...); never null.
const char* topic_name(Topic topic);

// Writers of AgentPose and AgentStatus offer, and the link's readers request, this deadline
// per instance: a peer silent for longer is counted in TopicCounters::deadline_missed. Any other
// writer of those topics must offer the same or a shorter deadline, or DDS will not match it.
inline constexpr double kLivenessDeadline_s = 1.0;

}  // namespace dfcov::dds
