// The partition binding of agent ids (firmware/dds partitions.hpp, docs/security.md): a
// sample of an agent-keyed topic is delivered only when its id is the one the partition of
// its writer's publisher names. A DdsLink (agent 3) listens; raw Cyclone writers in one
// process play the other side, since a DdsLink itself cannot write another agent's id:
//  - in "dfcov.agent.1", a pose of agent 1: delivered;
//  - in "dfcov.agent.1", a pose claiming agent 2: dropped, counted rejected and wrong_partition;
//  - in "dfcov.agent.x" (matches the readers' wildcard, binds no id): dropped and counted;
//  - a DdsLink of agent 5 (its own partition): delivered, so links still hear each other.
// Plus the partition names themselves (agent_of_partition).
#include <memory>

#include <dds/dds.h>

#include "dds_test_support.hpp"
#include "dfcov/dds/dds_link.hpp"
#include "dfcov/dds/partitions.hpp"
#include "dfcov_test.hpp"  // last

namespace {

using dfcov::Status;
using dfcov::dds::DdsLink;
using dfcov::dds::Topic;

// A writer of AgentPose in one partition, with the QoS the link's readers ask for.
struct RawPoseWriter {
  dds_entity_t participant = 0;
  dds_entity_t writer = 0;
  explicit RawPoseWriter(const char* partition) {
    participant = dds_create_participant(dfcov::test::private_domain_id(), nullptr, nullptr);
    assert_true(participant > 0);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_partition1(qos, partition);
    const dds_entity_t publisher = dds_create_publisher(participant, qos, nullptr);
    dds_delete_qos(qos);
    assert_true(publisher > 0);
    qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_deadline(qos, DDS_SECS(1));
    dds_qset_ignorelocal(qos, DDS_IGNORELOCAL_PARTICIPANT);
    const dds_entity_t topic = dds_create_topic(participant, &dfcov_msg_AgentPose_desc, "dfcov/AgentPose", qos, nullptr);
    assert_true(topic > 0);
    writer = dds_create_writer(publisher, topic, qos, nullptr);
    dds_delete_qos(qos);
    assert_true(writer > 0);
  }
  ~RawPoseWriter() { dds_delete(participant); }
  void write(std::uint16_t id, double time_s) {
    dfcov_msg_AgentPose p{};
    p.agent_id = id;
    p.time_s = time_s;
    (void)dds_write(writer, &p);
  }
};

std::unique_ptr<DdsLink> link_of(std::uint16_t id, dfcov::dds::TopicMask publishes, dfcov::dds::TopicMask subscribes) {
  auto link = std::make_unique<DdsLink>();
  dfcov::dds::LinkConfig c;
  c.agent_id = id;
  c.domain_id = dfcov::test::private_domain_id();
  c.publishes = publishes;
  c.subscribes = subscribes;
  assert_int_equal(static_cast<int>(link->start(c)), static_cast<int>(Status::ok));
  return link;
}

void partition_names_bind_one_id_each(void** /*state*/) {
  using dfcov::dds::agent_of_partition;
  assert_string_equal(dfcov::dds::agent_partition(7).c_str(), "dfcov.agent.7");
  assert_int_equal(*agent_of_partition("dfcov.agent.7"), 7);
  assert_int_equal(*agent_of_partition("dfcov.agent.65535"), 65535);
  assert_int_equal(*agent_of_partition("dfcov.agent.0"), 0);
  for (const char* bad : {"dfcov.agent.", "dfcov.agent.07", "dfcov.agent.65536", "dfcov.agent.7x", "dfcov.agent.*",
                          "dfcov.agent.-1", "", "dfcov.agents.7", "other.7"}) {
    if (agent_of_partition(bad).has_value()) fail_msg("'%s' must bind no id", bad);
  }
  assert_false(agent_of_partition(nullptr).has_value());
}

void a_sample_must_match_its_writers_partition(void** /*state*/) {
  const auto poses = dfcov::dds::topic_mask(Topic::agent_pose);
  auto listener = link_of(3, 0, poses);
  auto peer = link_of(5, poses, 0);
  RawPoseWriter one("dfcov.agent.1");
  RawPoseWriter nobody("dfcov.agent.x");
  bool heard_1 = false;
  bool heard_5 = false;
  double t_s = 0.0;
  // Keep writing until the honest ones have arrived and the liars have been dropped at least
  // once each (discovery decides when the first sample of each gets through).
  const bool done = dfcov::test::wait_until(
      [&] {
        return heard_1 && heard_5 && listener->counters(Topic::agent_pose).wrong_partition >= 2;
      },
      [&] {
        t_s += 0.01;
        one.write(1, t_s);
        one.write(2, t_s);  // agent 1's writer speaking for agent 2
        nobody.write(4, t_s);
        dfcov_msg_AgentPose own{};
        own.agent_id = 5;
        own.time_s = t_s;
        (void)peer->publish(own);
        dfcov_msg_AgentPose in{};
        while (listener->take(in)) {
          if (in.agent_id == 2 || in.agent_id == 4) fail_msg("pose of agent %u delivered from a wrong partition", in.agent_id);
          heard_1 = heard_1 || in.agent_id == 1;
          heard_5 = heard_5 || in.agent_id == 5;
        }
      });
  const dfcov::dds::TopicCounters c = listener->counters(Topic::agent_pose);
  std::printf("received %llu, rejected %llu (wrong partition %llu)\n", static_cast<unsigned long long>(c.received),
              static_cast<unsigned long long>(c.rejected), static_cast<unsigned long long>(c.wrong_partition));
  assert_true(done);
  assert_true(c.rejected >= c.wrong_partition);
  // The drops are not id conflicts: nobody took the lie for agent 2's state.
  assert_int_equal(listener->id_conflicts(), 0);
  assert_int_equal(listener->wrong_partition(), c.wrong_partition);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(partition_names_bind_one_id_each),
      cmocka_unit_test(a_sample_must_match_its_writers_partition),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
