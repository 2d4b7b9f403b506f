#include "launcher/launcher_link.hpp"

#include "dfcov/dds/message_traits.hpp"
#include "processes/outbox_writes.hpp"

namespace dfcov::launcher {

using dds::Topic;

namespace {
constexpr double kFlushTimeout_s = 2.0;
}  // namespace

LauncherLink::LauncherLink() : link_(std::make_unique<dds::DdsLink>()) {}
LauncherLink::~LauncherLink() { stop(); }

std::string LauncherLink::start(std::uint32_t domain_id) {
  dds::LinkConfig config;
  config.agent_id = 0;  // writes no agent-keyed topic
  config.domain_id = domain_id;
  config.publishes = dds::topic_mask(Topic::mission, Topic::density_tile, Topic::estop);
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

std::string LauncherLink::publish(const sim::MissionMessages& messages) {
  if (messages.mission.density_tile_count > 0) {
    for (const dfcov_msg_DensityTile& tile : messages.tiles) {
      if (!sim::publish_without_overwrite(*link_, tile, kFlushTimeout_s)) return "DensityTile not written";
    }
    if (!sim::flush_topic(*link_, Topic::density_tile, kFlushTimeout_s)) return "DensityTile not written";
  }
  if (!sim::publish_without_overwrite(*link_, messages.mission, kFlushTimeout_s) ||
      !sim::flush_topic(*link_, Topic::mission, kFlushTimeout_s)) {
    return "Mission not written";
  }
  return {};
}

std::string LauncherLink::publish(const dfcov_msg_EStop& stop) {
  if (!sim::publish_without_overwrite(*link_, stop, kFlushTimeout_s) ||
      !sim::flush_topic(*link_, Topic::estop, kFlushTimeout_s)) {
    return "EStop not written";
  }
  return {};
}

}  // namespace dfcov::launcher
