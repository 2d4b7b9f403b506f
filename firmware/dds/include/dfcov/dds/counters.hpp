#pragma once
// What a DdsLink has done on one topic since start(). Read from any thread at any time.
#include <atomic>
#include <cstdint>

namespace dfcov::dds {

struct TopicCounters {
  std::uint64_t published = 0;           // accepted from the loop into the outbox
  std::uint64_t outbox_overwritten = 0;  // replaced by a newer one before the I/O thread sent it
  std::uint64_t written = 0;             // handed to Cyclone (dds_write returned ok)
  std::uint64_t write_failed = 0;        // dds_write returned an error
  std::uint64_t received = 0;            // valid samples put into the inbox
  std::uint64_t inbox_dropped = 0;       // oldest inbox items dropped: the loop did not drain in time
  std::uint64_t rejected = 0;            // a count beyond its array, or wrong_partition: not delivered
  // Of those rejected: an agent-keyed sample whose id is not the one its writer's partition
  // binds (partitions.hpp), or from a writer the reader no longer knows.
  std::uint64_t wrong_partition = 0;
  std::uint64_t ignored = 0;             // sensor data about another agent
  std::uint64_t deadline_missed = 0;     // a peer's instance went silent past kLivenessDeadline_s
  std::uint64_t limit_rejected = 0;      // refused by the reader's resource limits (resource_limits.hpp)
  // Writers found speaking for an agent id that another writer still on the network holds
  // (detail/writer_claims.hpp), and the last such id.
  std::uint64_t id_conflicts = 0;
  std::uint32_t last_conflict_id = 0;
};

namespace detail {

// Each field has one writing thread; relaxed atomics make reading them from another thread
// well-defined without ordering anything else.
struct AtomicTopicCounters {
  std::atomic<std::uint64_t> published{0};
  std::atomic<std::uint64_t> outbox_overwritten{0};
  std::atomic<std::uint64_t> written{0};
  std::atomic<std::uint64_t> write_failed{0};
  std::atomic<std::uint64_t> received{0};
  std::atomic<std::uint64_t> inbox_dropped{0};
  std::atomic<std::uint64_t> rejected{0};
  std::atomic<std::uint64_t> wrong_partition{0};
  std::atomic<std::uint64_t> ignored{0};
  std::atomic<std::uint64_t> deadline_missed{0};
  std::atomic<std::uint64_t> limit_rejected{0};
  std::atomic<std::uint64_t> id_conflicts{0};
  std::atomic<std::uint32_t> last_conflict_id{0};

  static void add(std::atomic<std::uint64_t>& counter, std::uint64_t n) {
    counter.store(counter.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
  }

  TopicCounters snapshot() const {
    TopicCounters c;
    c.published = published.load(std::memory_order_relaxed);
    c.outbox_overwritten = outbox_overwritten.load(std::memory_order_relaxed);
    c.written = written.load(std::memory_order_relaxed);
    c.write_failed = write_failed.load(std::memory_order_relaxed);
    c.received = received.load(std::memory_order_relaxed);
    c.inbox_dropped = inbox_dropped.load(std::memory_order_relaxed);
    c.rejected = rejected.load(std::memory_order_relaxed);
    c.wrong_partition = wrong_partition.load(std::memory_order_relaxed);
    c.ignored = ignored.load(std::memory_order_relaxed);
    c.deadline_missed = deadline_missed.load(std::memory_order_relaxed);
    c.limit_rejected = limit_rejected.load(std::memory_order_relaxed);
    c.id_conflicts = id_conflicts.load(std::memory_order_relaxed);
    c.last_conflict_id = last_conflict_id.load(std::memory_order_relaxed);
    return c;
  }
};

}  // namespace detail
}  // namespace dfcov::dds
