#pragma once
// One topic of a DdsLink: its Cyclone entities (touched only by the I/O thread, after start)
// and its two mailboxes (the loop thread's only contact). Internal to DdsLink.
#include <array>
#include <cstddef>
#include <cstdint>

#include <dds/dds.h>

#include "dfcov/common/status.hpp"
#include "dfcov/dds/counters.hpp"
#include "dfcov/dds/mailbox.hpp"
#include "dfcov/dds/message_traits.hpp"
#include "dfcov/dds/resource_limits.hpp"
#include "dfcov/dds/detail/partition_groups.hpp"
#include "dfcov/dds/detail/writer_claims.hpp"
#include "dfcov/dds/detail/writer_partitions.hpp"

namespace dfcov::dds::detail {

// The QoS of a topic (docs/dds.md); the caller owns the result (dds_delete_qos).
dds_qos_t* make_topic_qos(Topic topic);
// The topic's QoS and a reader's resource limits (resource_limits.hpp): readers only. The
// simulator's and the launcher's writers are bounded by the keys: their latest missions (one
// instance) and the latest tile at each place of the map.
dds_qos_t* make_reader_qos(Topic topic);
bool has_liveness_deadline(Topic topic);

// The key of the instance an `own` topic's writer registers at start.
inline void set_own_id(dfcov_msg_AgentPose& m, std::uint16_t id) { m.agent_id = id; }
inline void set_own_id(dfcov_msg_AgentDescriptor& m, std::uint16_t id) { m.agent_id = id; }
inline void set_own_id(dfcov_msg_AgentStatus& m, std::uint16_t id) { m.agent_id = id; }
inline void set_own_id(dfcov_msg_CoverageSample& m, std::uint16_t id) { m.source_id = id; }
inline void set_own_id(dfcov_msg_CoverageTile& m, std::uint16_t id) { m.source_id = id; }  // tile (0, 0)
inline void set_own_id(dfcov_msg_WaypointClaim& m, std::uint16_t id) { m.source_id = id; }
inline void set_own_id(dfcov_msg_StepDone& m, std::uint16_t id) { m.agent_id = id; }
inline void set_own_id(dfcov_msg_ConnectivityState& m, std::uint16_t id) { m.source_id = id; }
template <typename T>
void set_own_id(T& /*message*/, std::uint16_t /*id*/) {}
// The key of the instance a sensor writer registers: the robot it writes to.
inline void set_sensor_id(dfcov_msg_MocapPose& m, std::uint16_t id) { m.agent_id = id; }
inline void set_sensor_id(dfcov_msg_ProximityScan& m, std::uint16_t id) { m.agent_id = id; }
template <typename T>
void set_sensor_id(T& /*message*/, std::uint16_t /*id*/) {}

struct ChannelSetup {
  dds_entity_t participant = 0;
  dds_entity_t waitset = 0;
  // Parents of the agent-keyed topics' writers and readers: a publisher in the agent's own
  // partition and a subscriber to every agent's (partitions.hpp). Other topics hang off the
  // participant (default partition).
  dds_entity_t agent_publisher = 0;
  dds_entity_t agent_subscriber = 0;
  std::uint16_t agent_id = 0;
  bool publish = false;
  bool subscribe = false;
  bool own_sensor_data_only = true;
  bool wakes_io = true;  // the reader's arrivals wake the I/O thread (LinkConfig::io_wakes_on)
  // Sensor topics: the robots a publisher writes to (LinkConfig::sensor_targets).
  const std::uint16_t* sensor_targets = nullptr;
  std::size_t sensor_target_count = 0;
};

class ChannelBase {
 public:
  virtual ~ChannelBase() = default;
  // I/O thread only.
  virtual dds_return_t open(const ChannelSetup& setup) = 0;
  // True when it delivered at least one sample to the inbox.
  virtual bool take_all() = 0;
  // Two phases for a topic that closes a batch (SimClock, StepDone): stage() takes what is
  // there now (up to one batch) without delivering it; deliver_staged() delivers it later in
  // the round, after the topics whose samples were sent before it.
  virtual void stage() = 0;
  virtual bool deliver_staged() = 0;
  // The same on the way out: what the loop had published when stage_sends() ran is written by
  // send_staged(), after the topics it published before it.
  virtual void stage_sends() = 0;
  virtual void send_staged() = 0;
  virtual void send_all() = 0;
  TopicCounters counters() const { return counters_.snapshot(); }

 protected:
  AtomicTopicCounters counters_;
};

template <typename T>
class Channel final : public ChannelBase {
  using Traits = MessageTraits<T>;
  static constexpr std::size_t kTakeBatch = 8;
  static constexpr bool kAgentKeyed = Traits::kAddressing == Addressing::own;
  static constexpr bool kSensor = Traits::kAddressing == Addressing::sensor;

 public:
  static constexpr Topic kTopic = Traits::kTopic;

  Channel() {
    for (std::size_t i = 0; i < kTakeBatch; ++i) take_ptrs_[i] = &take_buffer_[i];
  }

  // Entities are created once; the own instance is registered here so that writes find it
  // (a best-effort writer otherwise allocates per write in 0.10.2).
  dds_return_t open(const ChannelSetup& setup) override {
    setup_ = setup;
    // A restart must not reuse handles the previous participant took with it.
    topic_ = writer_ = reader_ = read_condition_ = 0;
    sensor_writer_count_ = 0;
    if (!setup.publish && !setup.subscribe) return DDS_RETCODE_OK;
    dds_qos_t* qos = make_topic_qos(Traits::kTopic);
    dds_return_t rc = DDS_RETCODE_OK;
    topic_ = dds_create_topic(setup.participant, Traits::descriptor(), topic_name(Traits::kTopic), qos, nullptr);
    if (topic_ < 0) rc = topic_;
    if (rc == DDS_RETCODE_OK && setup.publish && kSensor) rc = open_sensor_writers(setup, qos);
    if (rc == DDS_RETCODE_OK && setup.publish && !kSensor) {
      writer_ = dds_create_writer(kAgentKeyed ? setup.agent_publisher : setup.participant, topic_, qos, nullptr);
      if (writer_ < 0) rc = writer_;
      if (rc == DDS_RETCODE_OK && Traits::kAddressing == Addressing::own) {
        T key{};
        set_own_id(key, setup.agent_id);
        rc = dds_register_instance(writer_, &own_instance_, &key);
      }
    }
    claims_.clear();
    partitions_.clear();
    if (rc == DDS_RETCODE_OK && setup.publish && Traits::kAddressing == Addressing::own) {
      dds_instance_handle_t own_writer = 0;
      rc = dds_get_instance_handle(writer_, &own_writer);
      if (rc == DDS_RETCODE_OK) claims_.hold_own(setup.agent_id, own_writer);
    }
    if (rc == DDS_RETCODE_OK && setup.subscribe) {
      dds_qos_t* reader_qos = make_reader_qos(Traits::kTopic);
      dds_entity_t parent = kAgentKeyed ? setup.agent_subscriber : setup.participant;
      if (kSensor) parent = create_sensor_subscriber(setup.participant, setup.own_sensor_data_only, setup.agent_id);
      reader_ = parent < 0 ? parent : dds_create_reader(parent, topic_, reader_qos, nullptr);
      dds_delete_qos(reader_qos);
      if (reader_ < 0) rc = reader_;
      if (rc == DDS_RETCODE_OK && setup.wakes_io) {
        read_condition_ = dds_create_readcondition(reader_, DDS_ANY_STATE);
        if (read_condition_ < 0) rc = read_condition_;
        if (rc == DDS_RETCODE_OK) rc = dds_waitset_attach(setup.waitset, read_condition_, 0);
      }
    }
    dds_delete_qos(qos);
    return rc;
  }

  bool take_all() override {
    if (reader_ <= 0) return false;
    bool delivered = false;
    for (;;) {
      const dds_return_t n = dds_take(reader_, take_ptrs_.data(), infos_.data(), kTakeBatch, kTakeBatch);
      if (n <= 0) break;
      for (dds_return_t i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (infos_[k].valid_data && deliver(take_buffer_[k], infos_[k])) delivered = true;
      }
      if (static_cast<std::size_t>(n) < kTakeBatch) break;
    }
    dds_sample_rejected_status_t rejected{};
    if (dds_get_sample_rejected_status(reader_, &rejected) == DDS_RETCODE_OK && rejected.total_count_change > 0) {
      AtomicTopicCounters::add(counters_.limit_rejected, static_cast<std::uint64_t>(rejected.total_count_change));
    }
    if (has_liveness_deadline(Traits::kTopic)) {
      dds_requested_deadline_missed_status_t status{};
      if (dds_get_requested_deadline_missed_status(reader_, &status) == DDS_RETCODE_OK && status.total_count_change > 0) {
        AtomicTopicCounters::add(counters_.deadline_missed, status.total_count_change);
      }
    }
    return delivered;
  }

  void stage() override {
    staged_ = 0;
    if (reader_ <= 0) return;
    const dds_return_t n = dds_take(reader_, take_ptrs_.data(), infos_.data(), kTakeBatch, kTakeBatch);
    if (n > 0) staged_ = static_cast<std::size_t>(n);
  }

  bool deliver_staged() override {
    bool delivered = false;
    for (std::size_t k = 0; k < staged_; ++k) {
      if (infos_[k].valid_data && deliver(take_buffer_[k], infos_[k])) delivered = true;
    }
    staged_ = 0;
    return delivered;
  }

  void send_all() override {
    if (!writes()) return;
    while (outbox_.pop(write_buffer_)) write_one(write_buffer_);
  }

  void stage_sends() override {
    staged_sends_ = 0;
    if (!writes()) return;
    while (staged_sends_ < kStagedSends && outbox_.pop(send_stage_[staged_sends_])) ++staged_sends_;
  }

  void send_staged() override {
    for (std::size_t k = 0; k < staged_sends_; ++k) write_one(send_stage_[k]);
    staged_sends_ = 0;
  }

  // Loop thread.
  Status publish(const T& message) {
    if (!writes()) return Status::not_configured;
    if (Traits::kAddressing == Addressing::own && Traits::id(message) != setup_.agent_id) {
      return Status::invalid_argument;
    }
    if (kSensor && sensor_writer(Traits::id(message)) <= 0) return Status::invalid_argument;
    if (outbox_.push(message)) AtomicTopicCounters::add(counters_.outbox_overwritten, 1);
    AtomicTopicCounters::add(counters_.published, 1);
    return Status::ok;
  }
  bool take(T& out) { return inbox_.pop(out); }
  std::size_t inbox_size() const { return inbox_.size(); }

 private:
  bool writes() const { return writer_ > 0 || sensor_writer_count_ > 0; }

  // One writer per robot, each under a publisher in that robot's sensor partition, its
  // instance registered (as for the own topics: a best-effort writer allocates per write
  // otherwise).
  dds_return_t open_sensor_writers(const ChannelSetup& setup, const dds_qos_t* qos) {
    if (setup.sensor_target_count > sensor_writers_.size()) return DDS_RETCODE_BAD_PARAMETER;
    for (std::size_t i = 0; i < setup.sensor_target_count; ++i) {
      const std::uint16_t id = setup.sensor_targets[i];
      const dds_entity_t publisher = create_sensor_publisher(setup.participant, id);
      if (publisher < 0) return publisher;
      const dds_entity_t writer = dds_create_writer(publisher, topic_, qos, nullptr);
      if (writer < 0) return writer;
      T key{};
      set_sensor_id(key, id);
      dds_instance_handle_t instance = 0;
      const dds_return_t rc = dds_register_instance(writer, &instance, &key);
      if (rc != DDS_RETCODE_OK) return rc;
      sensor_writers_[sensor_writer_count_++] = SensorWriter{id, writer};
    }
    return DDS_RETCODE_OK;
  }

  // Linear: a publisher addresses one team, and a lookup costs far less than the datagram.
  dds_entity_t sensor_writer(std::uint32_t id) const {
    for (std::size_t i = 0; i < sensor_writer_count_; ++i) {
      if (sensor_writers_[i].id == id) return sensor_writers_[i].writer;
    }
    return 0;
  }

  void write_one(const T& sample) {
    const dds_entity_t writer = kSensor ? sensor_writer(Traits::id(sample)) : writer_;
    if (writer > 0 && dds_write(writer, &sample) == DDS_RETCODE_OK) {
      AtomicTopicCounters::add(counters_.written, 1);
    } else {
      AtomicTopicCounters::add(counters_.write_failed, 1);
    }
  }

  bool deliver(const T& sample, const dds_sample_info_t& info) {
    if (Traits::kAddressing == Addressing::own) {
      // The id must be the one the writer's partition binds: with DDS Security only robot <id>
      // may publish there, so this is what stops one robot speaking for another.
      if (!bound_to_writer(Traits::id(sample), info.publication_handle)) {
        AtomicTopicCounters::add(counters_.rejected, 1);
        AtomicTopicCounters::add(counters_.wrong_partition, 1);
        return false;
      }
      note_writer(Traits::id(sample), info.publication_handle);
    }
    if (Traits::kAddressing == Addressing::sensor && setup_.own_sensor_data_only &&
        Traits::id(sample) != setup_.agent_id) {
      AtomicTopicCounters::add(counters_.ignored, 1);
      return false;
    }
    if (!counts_fit(sample)) {
      AtomicTopicCounters::add(counters_.rejected, 1);
      return false;
    }
    if (inbox_.push(sample)) AtomicTopicCounters::add(counters_.inbox_dropped, 1);
    AtomicTopicCounters::add(counters_.received, 1);
    return true;
  }

  bool bound_to_writer(std::uint32_t id, dds_instance_handle_t writer) {
    const WriterPartitions::Binding b = partitions_.binding_of(
        writer, [this](dds_instance_handle_t w) { return look_up_writer_partition(reader_, w); });
    return b.id.has_value() && *b.id == id;
  }

  // Delivered all the same: the loop's gates judge the content; this only reports who speaks.
  void note_writer(std::uint32_t id, dds_instance_handle_t writer) {
    const ClaimVerdict v = claims_.offer(id, writer, [this](dds_instance_handle_t holder) {
      dds_builtintopic_endpoint_t* holder_data = dds_get_matched_publication_data(reader_, holder);
      if (holder_data == nullptr) return false;
      dds_builtintopic_free_endpoint(holder_data);
      return true;
    });
    if (v.new_conflict) {
      AtomicTopicCounters::add(counters_.id_conflicts, 1);
      counters_.last_conflict_id.store(id, std::memory_order_relaxed);
    }
  }

  struct SensorWriter {
    std::uint16_t id = 0;
    dds_entity_t writer = 0;
  };

  ChannelSetup setup_{};
  std::array<SensorWriter, kSensor ? kMaxSensorTargets : 0> sensor_writers_{};
  std::size_t sensor_writer_count_ = 0;
  WriterClaims claims_;
  WriterPartitions partitions_;
  dds_entity_t topic_ = 0;
  dds_entity_t writer_ = 0;
  dds_entity_t reader_ = 0;
  dds_entity_t read_condition_ = 0;
  dds_instance_handle_t own_instance_ = 0;
  Mailbox<T, Traits::kOutboxDepth> outbox_;
  Mailbox<T, Traits::kInboxDepth> inbox_;
  std::array<T, kTakeBatch> take_buffer_{};
  std::array<void*, kTakeBatch> take_ptrs_{};
  std::array<dds_sample_info_t, kTakeBatch> infos_{};
  std::size_t staged_ = 0;
  // Only the closing topics stage (both keep one sample in their outbox); one slot is enough.
  static constexpr std::size_t kStagedSends = 1;
  std::array<T, kStagedSends> send_stage_{};
  std::size_t staged_sends_ = 0;
  T write_buffer_{};
};

}  // namespace dfcov::dds::detail
