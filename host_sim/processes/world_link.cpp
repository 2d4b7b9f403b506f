#include "processes/world_link.hpp"

#include <chrono>

#include "dfcov/dds/message_traits.hpp"

namespace dfcov::sim {

using dds::Topic;

WorldLink::WorldLink() : link_(std::make_unique<dds::DdsLink>()) {}
WorldLink::~WorldLink() { stop(); }

std::string WorldLink::start(std::uint32_t domain_id, std::uint64_t run_id) {
  run_id_ = run_id;
  dds::LinkConfig config;
  config.agent_id = 0;  // the world writes no agent-keyed topic of its own
  config.domain_id = domain_id;
  config.publishes = dds::topic_mask(Topic::sim_clock, Topic::mocap_pose, Topic::proximity_scan, Topic::mission,
                                      Topic::density_tile);
  config.subscribes = dds::topic_mask(Topic::agent_pose, Topic::agent_status, Topic::step_done,
                                      Topic::agent_descriptor, Topic::connectivity_state);
  config.own_sensor_data_only = false;
  // The world waits for the agents' StepDone, at the join for their descriptors, and between
  // a step's consensus rounds for their states.
  config.wake_on = dds::topic_mask(Topic::step_done, Topic::agent_descriptor, Topic::connectivity_state);
  if (const Status s = link_->start(config); !is_ok(s)) {
    return std::string("DDS link: ") + status_name(s) + " (Cyclone " + std::to_string(link_->last_dds_error()) + ")";
  }
  return {};
}

void WorldLink::stop() { link_->stop(); }

bool WorldLink::flush(Topic topic, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  link_->wake_now();
  for (;;) {
    const std::uint64_t seen = link_->io_rounds();
    const dds::TopicCounters c = link_->counters(topic);
    if (c.written + c.write_failed + c.outbox_overwritten >= c.published) return c.write_failed == 0;
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::steady_clock::duration::zero()) return false;
    (void)link_->wait_io_round(seen, std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
  }
}

template <typename T>
bool WorldLink::publish_chunked(const T& message, Topic topic, std::size_t depth) {
  const dds::TopicCounters c = link_->counters(topic);
  const std::uint64_t waiting = c.published - c.written - c.write_failed - c.outbox_overwritten;
  if (waiting + 1 >= depth && !flush(topic)) return false;
  return is_ok(link_->publish(message));
}

bool WorldLink::publish_mission(const dfcov_msg_Mission& mission) {
  return publish_chunked(mission, Topic::mission, dds::MessageTraits<dfcov_msg_Mission>::kOutboxDepth);
}
bool WorldLink::publish_density_tile(const dfcov_msg_DensityTile& tile) {
  return publish_chunked(tile, Topic::density_tile, dds::MessageTraits<dfcov_msg_DensityTile>::kOutboxDepth);
}
bool WorldLink::publish_mocap(const dfcov_msg_MocapPose& pose) {
  return publish_chunked(pose, Topic::mocap_pose, dds::MessageTraits<dfcov_msg_MocapPose>::kOutboxDepth);
}
bool WorldLink::publish_scan(const dfcov_msg_ProximityScan& scan) {
  return publish_chunked(scan, Topic::proximity_scan, dds::MessageTraits<dfcov_msg_ProximityScan>::kOutboxDepth);
}
bool WorldLink::publish_clock(std::uint64_t step, double time_s, double period_s, std::uint8_t round) {
  dfcov_msg_SimClock clock{};
  clock.run_id = run_id_;
  clock.step = step;
  clock.time_s = time_s;
  clock.period_s = period_s;
  clock.round = round;
  // The link writes (and the agents deliver) a round's MocapPose and ProximityScan before its
  // SimClock.
  return is_ok(link_->publish(clock));
}

}  // namespace dfcov::sim
