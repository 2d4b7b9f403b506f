#pragma once
// Writing bursts through a DdsLink's small outbox rings (MocapPose and ProximityScan 8,
// DensityTile 32) without losing any: the simulator's and the launcher's writers wait for a
// ring to drain before it would overwrite, and for a topic to be on the wire before what must
// follow it (a Mission after its tiles).
#include <cstdint>

#include "dfcov/dds/dds_link.hpp"

namespace dfcov::sim {

// Waits (wall clock, at most timeout_s) until everything published on the topic has been
// written, or dropped and counted; false on a timeout or a failed write.
bool flush_topic(dds::DdsLink& link, dds::Topic topic, double timeout_s);

// Publishes `message`, first flushing its topic when the ring would overwrite an unwritten one.
template <typename T>
bool publish_without_overwrite(dds::DdsLink& link, const T& message, double flush_timeout_s) {
  constexpr dds::Topic kTopic = dds::MessageTraits<T>::kTopic;
  const dds::TopicCounters c = link.counters(kTopic);
  const std::uint64_t waiting = c.published - c.written - c.write_failed - c.outbox_overwritten;
  if (waiting + 1 >= dds::MessageTraits<T>::kOutboxDepth && !flush_topic(link, kTopic, flush_timeout_s)) return false;
  return is_ok(link.publish(message));
}

}  // namespace dfcov::sim
