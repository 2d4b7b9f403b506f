#include "dfcov/dds/dds_link.hpp"

#include <array>
#include <cstddef>
#include <string>
#include <utility>

#include "dfcov/dds/detail/partition_groups.hpp"
#include "dfcov/dds/partitions.hpp"

namespace dfcov::dds {
namespace {

// Upper bound on how long the I/O thread sleeps without a sample or a wake: the period at
// which it polls the liveness deadlines. Data and publishes wake it at once.
constexpr dds_duration_t kIdleWait_ns = DDS_MSECS(100);
constexpr dds_attach_t kGuardTag = 1;

// Write and delivery order within a round: a mission's density tiles before it, sensor data
// and consensus states before the clock (round) they belong to, the clock and StepDone last
// (see dds_link.hpp).
constexpr std::array<Topic, kTopicCount> kRoundOrder = {
    Topic::estop,          Topic::density_tile,    Topic::mission,          Topic::agent_descriptor, Topic::agent_pose,
    Topic::agent_status,   Topic::coverage_sample, Topic::coverage_tile,    Topic::waypoint_claim,
    Topic::connectivity_state, Topic::mocap_pose,  Topic::proximity_scan,   Topic::sim_clock,
    Topic::step_done};

constexpr bool lists_every_topic_once() {
  std::uint32_t seen = 0;
  for (const Topic t : kRoundOrder) seen |= topic_bit(t);
  return seen == (TopicMask{1} << kTopicCount) - 1;
}
static_assert(lists_every_topic_once(), "kRoundOrder must list every topic once");

// The topics that close a batch, staged first and handled last, on both sides. Out: what the
// loop published before a clock (or a StepDone) is in its outbox when the clock is staged, so
// it is written first. In: what was written before a clock reached its reader before it (one
// socket, one receive thread), so it is taken in the same round, and the inbox never shows the
// clock without it. (Handling the topics in this order alone is not enough: a round under way
// while the loop publishes can pass the earlier topics before they are filled.)
constexpr std::array<Topic, 2> kClosingTopics = {Topic::sim_clock, Topic::step_done};

constexpr bool is_closing(Topic topic) {
  for (const Topic t : kClosingTopics) {
    if (t == topic) return true;
  }
  return false;
}
static_assert(MessageTraits<dfcov_msg_SimClock>::kOutboxDepth == 1 && MessageTraits<dfcov_msg_StepDone>::kOutboxDepth == 1,
              "a closing topic stages one sample per round (Channel::kStagedSends)");
static_assert(kRoundOrder[kTopicCount - 2] == kClosingTopics[0] && kRoundOrder[kTopicCount - 1] == kClosingTopics[1],
              "the closing topics come last in the round");

}  // namespace

template <std::size_t... I>
std::array<detail::ChannelBase*, kTopicCount> DdsLink::make_table(std::index_sequence<I...>) {
  // The tuple is in Topic order, so a topic's index is its position.
  static_assert(((static_cast<std::size_t>(std::tuple_element_t<I, Channels>::kTopic) == I) && ...),
                "DdsLink::Channels must list the channels in Topic order");
  return {&std::get<I>(channels_)...};
}

DdsLink::DdsLink() : table_(make_table(std::make_index_sequence<kTopicCount>{})) {}
DdsLink::~DdsLink() { stop(); }

detail::ChannelBase& DdsLink::channel(Topic topic) { return *table_[static_cast<std::size_t>(topic)]; }
const detail::ChannelBase& DdsLink::channel(Topic topic) const { return *table_[static_cast<std::size_t>(topic)]; }

TopicCounters DdsLink::counters(Topic topic) const { return channel(topic).counters(); }

std::uint64_t DdsLink::id_conflicts() const {
  std::uint64_t n = 0;
  for (std::size_t t = 0; t < kTopicCount; ++t) n += counters(static_cast<Topic>(t)).id_conflicts;
  return n;
}

std::uint64_t DdsLink::wrong_partition() const {
  std::uint64_t n = 0;
  for (std::size_t t = 0; t < kTopicCount; ++t) n += counters(static_cast<Topic>(t)).wrong_partition;
  return n;
}

std::uint32_t DdsLink::last_conflict_id() const {
  std::uint32_t id = 0;
  for (std::size_t t = 0; t < kTopicCount; ++t) {
    const TopicCounters c = counters(static_cast<Topic>(t));
    if (c.id_conflicts > 0) id = c.last_conflict_id;
  }
  return id;
}

bool LinkConfig::add_sensor_target(std::uint16_t id) {
  for (std::size_t i = 0; i < sensor_target_count; ++i) {
    if (sensor_targets[i] == id) return false;
  }
  if (sensor_target_count == sensor_targets.size()) return false;
  sensor_targets[sensor_target_count++] = id;
  return true;
}

Status DdsLink::start(const LinkConfig& config) {
  if (running() || (config.publishes == 0 && config.subscribes == 0) ||
      config.sensor_target_count > config.sensor_targets.size()) {
    return Status::invalid_argument;
  }
  config_ = config;
  stop_requested_.store(false);
  wake_pending_.store(false);

  dds_return_t rc = DDS_RETCODE_OK;
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(config.domain_id), nullptr, nullptr);
  if (participant_ < 0) rc = participant_;
  if (rc == DDS_RETCODE_OK) {
    waitset_ = dds_create_waitset(participant_);
    if (waitset_ < 0) rc = waitset_;
  }
  if (rc == DDS_RETCODE_OK) {
    guard_ = dds_create_guardcondition(participant_);
    if (guard_ < 0) rc = guard_;
  }
  if (rc == DDS_RETCODE_OK) rc = dds_waitset_attach(waitset_, guard_, kGuardTag);
  if (rc == DDS_RETCODE_OK) rc = create_agent_groups(config);
  for (std::size_t i = 0; i < kTopicCount && rc == DDS_RETCODE_OK; ++i) {
    const auto topic = static_cast<Topic>(i);
    detail::ChannelSetup setup;
    setup.participant = participant_;
    setup.waitset = waitset_;
    setup.agent_publisher = agent_publisher_;
    setup.agent_subscriber = agent_subscriber_;
    setup.agent_id = config.agent_id;
    setup.publish = has_topic(config.publishes, topic);
    setup.subscribe = has_topic(config.subscribes, topic);
    setup.own_sensor_data_only = config.own_sensor_data_only;
    setup.wakes_io = has_topic(config.io_wakes_on, topic);
    setup.sensor_targets = config.sensor_targets.data();
    setup.sensor_target_count = config.sensor_target_count;
    rc = channel(topic).open(setup);
  }
  if (rc != DDS_RETCODE_OK) {
    last_dds_error_.store(rc);
    delete_entities();
    return Status::not_configured;
  }
  running_.store(true, std::memory_order_release);
  io_thread_ = std::thread([this] { run_io(); });
  return Status::ok;
}

dds_return_t DdsLink::create_agent_groups(const LinkConfig& config) {
  agent_publisher_ = detail::create_publisher_in(participant_, agent_partition(config.agent_id).c_str());
  agent_subscriber_ = detail::create_subscriber_in(participant_, kAgentPartitionPattern);
  if (agent_publisher_ < 0) return agent_publisher_;
  if (agent_subscriber_ < 0) return agent_subscriber_;
  return DDS_RETCODE_OK;
}

void DdsLink::stop() {
  if (!running()) return;
  stop_requested_.store(true);
  dds_set_guardcondition(guard_, true);
  if (io_thread_.joinable()) io_thread_.join();
  running_.store(false, std::memory_order_release);
  rounds_.release_all();
  arrivals_.release_all();
  delete_entities();
}

void DdsLink::delete_entities() {
  // Deleting the participant deletes everything under it; the channels' handles go stale but
  // are only used again after the next start() reopens them.
  if (participant_ > 0) dds_delete(participant_);
  participant_ = 0;
  waitset_ = 0;
  guard_ = 0;
  agent_publisher_ = 0;
  agent_subscriber_ = 0;
}

void DdsLink::wake_io() {
  // Only the first publish since the I/O thread last drained touches Cyclone.
  if (!wake_pending_.exchange(true, std::memory_order_acq_rel)) dds_set_guardcondition(guard_, true);
}

void DdsLink::release_wakes() {
  wakes_held_ = false;
  if (wake_while_held_) {
    wake_while_held_ = false;
    wake_io();
  }
}

void DdsLink::wake_now() {
  if (!running()) return;
  wake_while_held_ = false;
  wake_io();
}

bool DdsLink::wait_io_round(std::uint64_t seen, std::int64_t timeout_ns) {
  return running() && rounds_.wait_past(seen, timeout_ns, [this] { return !running(); });
}

bool DdsLink::wait_arrival(std::uint64_t seen, std::int64_t timeout_ns) {
  return running() && arrivals_.wait_past(seen, timeout_ns, [this] { return !running(); });
}

void DdsLink::run_io() {
  std::array<dds_attach_t, kTopicCount + 1> triggered{};
  while (!stop_requested_.load()) {
    (void)dds_waitset_wait(waitset_, triggered.data(), triggered.size(), kIdleWait_ns);
    io_wakeups_.store(io_wakeups_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    // Reset before draining: a publish after this point sets the guard again, so none is missed.
    bool ignored = false;
    (void)dds_take_guardcondition(guard_, &ignored);
    wake_pending_.store(false, std::memory_order_release);
    for (const Topic t : kClosingTopics) channel(t).stage_sends();
    for (const Topic t : kRoundOrder) {
      if (is_closing(t)) {
        channel(t).send_staged();
      } else {
        channel(t).send_all();
      }
    }
    for (const Topic t : kClosingTopics) channel(t).stage();
    bool arrived = false;
    for (const Topic t : kRoundOrder) {
      const bool delivered = is_closing(t) ? channel(t).deliver_staged() : channel(t).take_all();
      if (delivered && has_topic(config_.wake_on, t)) arrived = true;
    }
    rounds_.advance();
    if (arrived) arrivals_.advance();
  }
  // Flush what the loop published last so a final status or StepDone is not lost.
  for (const Topic t : kRoundOrder) channel(t).send_all();
  rounds_.advance();
}

}  // namespace dfcov::dds
