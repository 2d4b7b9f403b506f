#pragma once
// An agent's link to the team over Cyclone DDS, split so the control loop never waits for it.
//
// Two phases. start() creates the participant, topics, readers, writers (instances registered)
// and the I/O thread: it allocates and may take milliseconds. After it, the loop thread only
// copies into and out of fixed-size mailboxes (mailbox.hpp):
//  - publish(m): copies m into the topic's outbox (latest value wins, or a small ring for
//    tiles and samples) and wakes the I/O thread;
//  - take(m): copies the oldest received sample out of the topic's inbox (a ring; when full,
//    the oldest is dropped and counted).
// Neither allocates or blocks beyond one short mailbox copy. The one Cyclone call the loop
// makes is triggering the guard condition, and only when the I/O thread is not already due
// to wake: it takes an entity lock and signals a condition variable, and does not allocate
// (tests/dds/test_dds_zero_allocation.cpp).
//
// The I/O thread owns every other Cyclone call: it waits on a waitset (read conditions + the
// guard condition, with a timeout so the liveness deadlines are polled), takes into
// preallocated samples, and writes what the outboxes hold. Cyclone allocates inside its own
// threads and in this one; that never reaches the loop.
//
// Waiting: a caller with nothing to do until the team speaks (the lockstep agent waiting for
// the next SimClock, the simulator waiting for every StepDone) blocks in wait_arrival() until
// the I/O thread has delivered one of the config's `wake_on` topics, instead of polling: under
// user-mode Linux every poll is a context switch and a timer, and every other agent's message
// would be one more. This wait is the second place the loop thread blocks (after the mailbox
// copy), and only in lockstep, where waiting for the clock is the loop's period. Within a round,
// SimClock is written and delivered after the sensor topics and StepDone after everything else,
// so a clock in the inbox means its step's MocapPose is there too, and a StepDone means the
// agent's other messages of that tick are — unless one of them was lost (best effort) or is
// being repaired (reliable). The order holds for one writer participant and one reader.
//
// The object is large (its mailboxes, ~0.5 MB): give it static storage or allocate it before
// the run phase. Bytes are carried intact; the agent validates meaning (finite, in range).
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <tuple>
#include <utility>

#include "dfcov/common/status.hpp"
#include "dfcov/dds/counters.hpp"
#include "dfcov/dds/detail/channel.hpp"
#include "dfcov/dds/resource_limits.hpp"
#include "dfcov/dds/round_signal.hpp"
#include "dfcov/dds/topics.hpp"

namespace dfcov::dds {

struct LinkConfig {
  std::uint16_t agent_id = 0;
  std::uint32_t domain_id = 0;  // the DDS domain; the Cyclone configuration comes from CYCLONEDDS_URI
  TopicMask publishes = 0;
  TopicMask subscribes = 0;
  bool own_sensor_data_only = true;  // MocapPose / ProximityScan about other agents are ignored
  TopicMask wake_on = 0;             // a round that delivers one of these ends wait_arrival()
  // An arrival of one of these wakes the I/O thread at once. Any other waits in its reader for
  // the next round: a publish, a waking arrival or the idle timeout (100 ms) starts one, and
  // every round takes every reader. A lockstep agent needs nothing before its next SimClock, and
  // each early wake-up is two futex calls and two context switches (dear under user-mode Linux):
  // it wakes on what it waits for only. Default: every topic.
  TopicMask io_wakes_on = ~TopicMask{0};
  // A publisher of sensor data (MocapPose, ProximityScan) gets one writer per robot listed
  // here, each in that robot's sensor partition (partitions.hpp); publishing sensor data about
  // an id not listed is refused (invalid_argument). Unused by a link that writes no sensor data.
  std::array<std::uint16_t, kMaxSensorTargets> sensor_targets{};
  std::size_t sensor_target_count = 0;
  // Lists `id` in sensor_targets; false when it is already there or the list is full.
  bool add_sensor_target(std::uint16_t id);
};

class DdsLink {
 public:
  DdsLink();
  ~DdsLink();
  DdsLink(const DdsLink&) = delete;
  DdsLink& operator=(const DdsLink&) = delete;

  // invalid_argument: already started or nothing to do; not_configured: Cyclone refused an
  // entity (its return code in last_dds_error()), everything created so far is deleted.
  Status start(const LinkConfig& config);
  // Stops and joins the I/O thread and deletes the participant. Idempotent.
  void stop();
  bool running() const { return running_.load(std::memory_order_acquire); }

  // Loop thread. not_configured: not started or the topic not in `publishes`;
  // invalid_argument: an own-keyed message (pose, status, ...) with another agent's id.
  template <typename T>
  Status publish(const T& message) {
    if (!running()) return Status::not_configured;
    const Status status = channel<T>().publish(message);
    if (status == Status::ok) {
      if (wakes_held_) {
        wake_while_held_ = true;
      } else {
        wake_io();
      }
    }
    return status;
  }
  // Loop thread. Oldest first; false when nothing is waiting (or not subscribed).
  template <typename T>
  bool take(T& out) {
    return channel<T>().take(out);
  }
  template <typename T>
  std::size_t pending() const {
    return channel<T>().inbox_size();
  }

  // Loop thread. Between hold_wakes() and release_wakes() publishes do not wake the I/O thread;
  // release_wakes() wakes it once if any did, so one tick's messages go out in one round
  // (otherwise on one CPU the woken I/O thread can run, and switch back, after each publish).
  void hold_wakes() { wakes_held_ = true; }
  void release_wakes();
  // Wakes the I/O thread now, wakes held or not (before waiting for what it writes).
  void wake_now();

  // Completed I/O rounds (each: everything published before it began written — a SimClock or
  // StepDone published during a round waits for the next — and everything received delivered).
  std::uint64_t io_rounds() const { return rounds_.count(); }
  // Rounds that delivered a `wake_on` topic.
  std::uint64_t arrivals() const { return arrivals_.count(); }
  // Block until the count passes `seen` or timeout_ns passed (or the link stops); true when it
  // moved. Read the count before looking at the inboxes, then wait on it: nothing is missed.
  // Lockstep and tools only: a periodic control loop never calls them.
  bool wait_io_round(std::uint64_t seen, std::int64_t timeout_ns);
  bool wait_arrival(std::uint64_t seen, std::int64_t timeout_ns);

  TopicCounters counters(Topic topic) const;
  // Over every topic: writers found speaking for an agent id another writer holds
  // (detail/writer_claims.hpp), and the id of the last one found (0 before any).
  std::uint64_t id_conflicts() const;
  std::uint32_t last_conflict_id() const;
  // Over every topic: samples dropped because their id is not the one their writer's partition
  // binds (TopicCounters::wrong_partition, partitions.hpp).
  std::uint64_t wrong_partition() const;
  std::int32_t last_dds_error() const { return last_dds_error_.load(std::memory_order_relaxed); }
  std::uint64_t io_wakeups() const { return io_wakeups_.load(std::memory_order_relaxed); }
  const LinkConfig& config() const { return config_; }

 private:
  using Channels = std::tuple<
      detail::Channel<dfcov_msg_AgentPose>, detail::Channel<dfcov_msg_AgentDescriptor>,
      detail::Channel<dfcov_msg_AgentStatus>, detail::Channel<dfcov_msg_CoverageSample>,
      detail::Channel<dfcov_msg_CoverageTile>, detail::Channel<dfcov_msg_WaypointClaim>,
      detail::Channel<dfcov_msg_StepDone>, detail::Channel<dfcov_msg_Mission>,
      detail::Channel<dfcov_msg_DensityTile>, detail::Channel<dfcov_msg_SimClock>,
      detail::Channel<dfcov_msg_MocapPose>, detail::Channel<dfcov_msg_ProximityScan>,
      detail::Channel<dfcov_msg_ConnectivityState>, detail::Channel<dfcov_msg_EStop>>;

  template <typename T>
  detail::Channel<T>& channel() {
    return std::get<detail::Channel<T>>(channels_);
  }
  template <typename T>
  const detail::Channel<T>& channel() const {
    return std::get<detail::Channel<T>>(channels_);
  }
  detail::ChannelBase& channel(Topic topic);
  const detail::ChannelBase& channel(Topic topic) const;

  template <std::size_t... I>
  std::array<detail::ChannelBase*, kTopicCount> make_table(std::index_sequence<I...>);
  void wake_io();
  void run_io();
  void delete_entities();
  // The publisher in the agent's own partition and the subscriber to every agent's.
  dds_return_t create_agent_groups(const LinkConfig& config);

  LinkConfig config_{};
  Channels channels_;
  std::array<detail::ChannelBase*, kTopicCount> table_;
  dds_entity_t participant_ = 0;
  dds_entity_t waitset_ = 0;
  dds_entity_t guard_ = 0;
  dds_entity_t agent_publisher_ = 0;
  dds_entity_t agent_subscriber_ = 0;
  std::thread io_thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> wake_pending_{false};
  std::atomic<std::int32_t> last_dds_error_{0};
  std::atomic<std::uint64_t> io_wakeups_{0};
  RoundSignal rounds_;
  RoundSignal arrivals_;
  bool wakes_held_ = false;       // loop thread only
  bool wake_while_held_ = false;  // loop thread only
};

}  // namespace dfcov::dds
