#include "launcher/launcher_link.hpp"

#include <chrono>

#include "dfcov/dds/message_traits.hpp"

namespace dfcov::launcher {

using dds::Topic;

LauncherLink::LauncherLink() : link_(std::make_unique<dds::DdsLink>()) {}
LauncherLink::~LauncherLink() { stop(); }

std::string LauncherLink::start(std::uint32_t domain_id) {
  dds::LinkConfig config;
  config.agent_id = 0;  // writes no agent-keyed topic
  config.domain_id = domain_id;
  config.publishes = dds::topic_mask(Topic::mission, Topic::density_tile);
  config.subscribes = dds::topic_mask(Topic::agent_status);
  config.own_sensor_data_only = false;  // reads no sensor topic; said for clarity
  config.wake_on = dds::topic_mask(Topic::agent_status);
  if (const Status s = link_->start(config); !is_ok(s)) {
    return std::string("DDS link: ") + status_name(s) + " (Cyclone " + std::to_string(link_->last_dds_error()) + ")";
  }
  return {};
}

void LauncherLink::stop() { link_->stop(); }

void LauncherLink::wait_for_status(double timeout_s) {
  const std::uint64_t seen = link_->arrivals();
  if (link_->pending<dfcov_msg_AgentStatus>() > 0) return;
  (void)link_->wait_arrival(seen, static_cast<std::int64_t>(timeout_s * 1e9));
}

// Everything published on the topic written (or dropped and counted), as WorldLink::flush.
bool LauncherLink::flush(Topic topic, double timeout_s) {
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

// The outboxes are small rings (DensityTile 32): wait for the ring to drain before it is full,
// so no tile is overwritten before it is written.
template <typename T>
bool LauncherLink::publish_chunked(const T& message, Topic topic) {
  const dds::TopicCounters c = link_->counters(topic);
  const std::uint64_t waiting = c.published - c.written - c.write_failed - c.outbox_overwritten;
  if (waiting + 1 >= dds::MessageTraits<T>::kOutboxDepth && !flush(topic)) return false;
  return is_ok(link_->publish(message));
}

std::string LauncherLink::publish(const sim::MissionMessages& messages) {
  if (messages.mission.density_tile_count > 0) {
    for (const dfcov_msg_DensityTile& tile : messages.tiles) {
      if (!publish_chunked(tile, Topic::density_tile)) return "DensityTile not written";
    }
    if (!flush(Topic::density_tile)) return "DensityTile not written";
  }
  if (!publish_chunked(messages.mission, Topic::mission) || !flush(Topic::mission)) return "Mission not written";
  return {};
}

}  // namespace dfcov::launcher
