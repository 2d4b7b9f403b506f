#include "processes/world_link.hpp"

#include "dfcov/dds/message_traits.hpp"
#include "processes/outbox_writes.hpp"

namespace dfcov::sim {

using dds::Topic;

namespace {
constexpr double kFlushTimeout_s = 1.0;
}  // namespace

WorldLink::WorldLink() : link_(std::make_unique<dds::DdsLink>()) {}
WorldLink::~WorldLink() { stop(); }

std::string WorldLink::start(std::uint32_t domain_id, std::uint64_t run_id,
                             const std::vector<std::uint16_t>& agent_ids) {
  run_id_ = run_id;
  dds::LinkConfig config;
  config.agent_id = 0;  // the world writes no agent-keyed topic of its own
  config.domain_id = domain_id;
  config.publishes = dds::topic_mask(Topic::sim_clock, Topic::mocap_pose, Topic::proximity_scan, Topic::mission,
                                      Topic::density_tile);
  // No AgentPose: the plant knows where each robot is, and AgentStatus carries its mode.
  config.subscribes = dds::topic_mask(Topic::agent_status, Topic::step_done,
                                      Topic::agent_descriptor, Topic::connectivity_state);
  config.own_sensor_data_only = false;
  for (const std::uint16_t id : agent_ids) {
    if (!config.add_sensor_target(id)) {
      return "DDS link: more than " + std::to_string(dds::kMaxSensorTargets) + " agents, or agent " +
             std::to_string(id) + " twice";
    }
  }
  // The world waits for the agents' StepDone, at the join for their descriptors, and between
  // a step's consensus rounds for their states.
  config.wake_on = dds::topic_mask(Topic::step_done, Topic::agent_descriptor, Topic::connectivity_state);
  // AgentStatus waits in its reader for the round a StepDone wakes.
  config.io_wakes_on = config.wake_on;
  if (const Status s = link_->start(config); !is_ok(s)) {
    return std::string("DDS link: ") + status_name(s) + " (Cyclone " + std::to_string(link_->last_dds_error()) + ")";
  }
  return {};
}

void WorldLink::stop() { link_->stop(); }

bool WorldLink::flush(Topic topic, double timeout_s) { return flush_topic(*link_, topic, timeout_s); }

bool WorldLink::publish_mission(const dfcov_msg_Mission& mission) {
  return publish_without_overwrite(*link_, mission, kFlushTimeout_s);
}
bool WorldLink::publish_density_tile(const dfcov_msg_DensityTile& tile) {
  return publish_without_overwrite(*link_, tile, kFlushTimeout_s);
}
bool WorldLink::publish_mocap(const dfcov_msg_MocapPose& pose) {
  return publish_without_overwrite(*link_, pose, kFlushTimeout_s);
}
bool WorldLink::publish_scan(const dfcov_msg_ProximityScan& scan) {
  return publish_without_overwrite(*link_, scan, kFlushTimeout_s);
}
bool WorldLink::publish_clock(std::uint64_t step, double time_s, double period_s, std::uint8_t round) {
  dfcov_msg_SimClock clock{};
  clock.run_id = run_id_;
  clock.step = step;
  clock.time_s = time_s;
  clock.period_s = period_s;
  clock.round = round;
  clock.monotonic_epoch_ns = monotonic_epoch_ns_;
  // The link writes (and the agents deliver) a round's MocapPose and ProximityScan before its
  // SimClock.
  return is_ok(link_->publish(clock));
}

}  // namespace dfcov::sim
