#include "processes/outbox_writes.hpp"

#include <chrono>

namespace dfcov::sim {

bool flush_topic(dds::DdsLink& link, dds::Topic topic, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  link.wake_now();
  for (;;) {
    const std::uint64_t seen = link.io_rounds();
    const dds::TopicCounters c = link.counters(topic);
    if (c.written + c.write_failed + c.outbox_overwritten >= c.published) return c.write_failed == 0;
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::steady_clock::duration::zero()) return false;
    (void)link.wait_io_round(seen, std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
  }
}

}  // namespace dfcov::sim
