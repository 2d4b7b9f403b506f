#pragma once
// The simulator's side of DDS: a DdsLink that writes SimClock, MocapPose, ProximityScan, Mission
// and DensityTile and reads what the agents say about themselves (their consensus states too).
// The link's outboxes are small rings (MocapPose and ProximityScan 8, DensityTile 32), so the
// world writes in chunks and waits for each to be on the wire. Every MocapPose and
// ProximityScan of a step goes out before its SimClock (the link's round order).
#include <memory>
#include <string>
#include <vector>

#include "dfcov/dds/dds_link.hpp"

namespace dfcov::sim {

class WorldLink {
 public:
  WorldLink();
  ~WorldLink();

  // Empty on success, else what failed. Every SimClock goes out with `run_id`.
  // agent_ids: the robots the world sends motion-capture fixes and scans to.
  std::string start(std::uint32_t domain_id, std::uint64_t run_id,
                    const std::vector<std::uint16_t>& agent_ids);
  void stop();

  // Each returns false when the link refused the message or did not get it written in time.
  bool publish_mission(const dfcov_msg_Mission& mission);
  bool publish_density_tile(const dfcov_msg_DensityTile& tile);
  bool publish_mocap(const dfcov_msg_MocapPose& pose);
  bool publish_scan(const dfcov_msg_ProximityScan& scan);
  bool publish_clock(std::uint64_t step, double time_s, double period_s, std::uint8_t round);
  // Real time: the CLOCK_MONOTONIC time (ns) at which the run's time was 0, sent in every
  // SimClock from now on (SimClock.monotonic_epoch_ns).
  void set_monotonic_epoch_ns(std::int64_t epoch_ns) { monotonic_epoch_ns_ = epoch_ns; }
  // Waits (wall clock, bounded) until everything published on the topic has been written.
  bool flush(dds::Topic topic, double timeout_s = 1.0);

  dds::DdsLink& link() { return *link_; }

 private:
  std::unique_ptr<dds::DdsLink> link_;  // ~0.5 MB of mailboxes: on the heap
  std::uint64_t run_id_ = 0;
  std::int64_t monotonic_epoch_ns_ = 0;
};

}  // namespace dfcov::sim
