// The QoS of every topic; docs/dds.md gives the reason for each choice. Readers and writers of
// a topic use the same QoS so that they always match.
#include <cstdint>

#include "dfcov/dds/detail/channel.hpp"
#include "dfcov/dds/resource_limits.hpp"

namespace dfcov::dds::detail {
namespace {

struct QosChoice {
  bool reliable;
  bool transient_local;
  std::int32_t depth;  // keep-last, per instance
};

QosChoice choice_for(Topic topic) {
  switch (topic) {
    case Topic::agent_pose: return {false, false, 1};
    case Topic::agent_descriptor: return {true, true, 1};
    case Topic::agent_status: return {true, false, 1};
    case Topic::coverage_sample: return {true, false, 8};
    case Topic::coverage_tile: return {true, false, 1};  // one instance per tile
    case Topic::waypoint_claim: return {true, true, 1};
    case Topic::step_done: return {true, false, 1};
    // One instance (no key): the latest missions, more than an agent's inbox holds, so a burst
    // of retasks reaches the inbox, which keeps the newest.
    case Topic::mission: return {true, true, 16};
    case Topic::density_tile: return {true, true, 1};  // one instance per tile
    case Topic::sim_clock: return {true, true, 1};
    case Topic::mocap_pose: return {false, false, 1};
    case Topic::proximity_scan: return {false, false, 1};
    case Topic::connectivity_state: return {false, false, 1};  // latest round wins
    case Topic::estop: return {true, true, 1};  // a robot that (re)starts must see an engaged one
  }
  return {true, false, 1};
}

// A reliable write may wait this long for room in the writer's history before failing; it
// only ever holds up the I/O thread.
constexpr dds_duration_t kReliableBlocking_ns = DDS_MSECS(100);

}  // namespace

bool has_liveness_deadline(Topic topic) {
  return topic == Topic::agent_pose || topic == Topic::agent_status;
}

dds_qos_t* make_topic_qos(Topic topic) {
  const QosChoice c = choice_for(topic);
  dds_qos_t* qos = dds_create_qos();
  if (c.reliable) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, kReliableBlocking_ns);
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_durability(qos, c.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, c.depth);
  if (has_liveness_deadline(topic)) {
    dds_qset_deadline(qos, static_cast<dds_duration_t>(kLivenessDeadline_s * 1e9));
  }
  // A link never hears itself (two links in one process still hear each other).
  dds_qset_ignorelocal(qos, DDS_IGNORELOCAL_PARTICIPANT);
  return qos;
}

dds_qos_t* make_reader_qos(Topic topic) {
  dds_qos_t* qos = make_topic_qos(topic);
  const std::int32_t depth = choice_for(topic).depth;
  const std::int32_t instances = max_reader_instances(topic);
  dds_qset_resource_limits(qos, instances * depth, instances, depth);
  return qos;
}

}  // namespace dfcov::dds::detail

namespace dfcov::dds {

std::int32_t max_reader_instances(Topic topic) {
  switch (topic) {
    case Topic::coverage_tile: return kMaxCoverageTileInstances;
    case Topic::mission: return 1;  // no key: one instance
    case Topic::density_tile: return kMaxDensityTileInstances;
    case Topic::sim_clock: return 1;  // no key: one instance
    default: return kMaxAgentInstances;
  }
}

}  // namespace dfcov::dds
