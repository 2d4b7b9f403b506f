// The loop side of a DdsLink does not touch the heap. Agent 1's loop thread (this test's main
// thread) publishes pose, status, coverage sample, tile and claim and drains every inbox, for
// DFCOV_DDS_LOOP_ITERATIONS iterations, while agent 2 (a second thread) exchanges the same
// traffic with it. Only allocations made on the loop thread are counted
// (thread_counting_allocator.hpp): Cyclone's threads and the links' I/O threads allocate as
// they like. Messages must have flowed both ways, or the test proves nothing.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>

#include "dds_test_support.hpp"
#include "dfcov/dds/dds_link.hpp"
#include "thread_counting_allocator.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

#ifndef DFCOV_DDS_LOOP_ITERATIONS
#define DFCOV_DDS_LOOP_ITERATIONS 5000
#endif

namespace {

using dfcov::Status;
using dfcov::dds::DdsLink;
using dfcov::dds::LinkConfig;
using dfcov::dds::Topic;
using dfcov::dds::topic_mask;

constexpr auto kTraffic = topic_mask(Topic::agent_pose, Topic::agent_status, Topic::coverage_sample,
                                     Topic::coverage_tile, Topic::waypoint_claim);

LinkConfig config_for(std::uint16_t agent_id) {
  LinkConfig config;
  config.agent_id = agent_id;
  config.domain_id = dfcov::test::private_domain_id();
  config.publishes = kTraffic;
  config.subscribes = kTraffic;
  return config;
}

struct Outgoing {
  dfcov_msg_AgentPose pose{};
  dfcov_msg_AgentStatus status{};
  dfcov_msg_CoverageSample sample{};
  dfcov_msg_CoverageTile tile{};
  dfcov_msg_WaypointClaim claim{};
};

// One tick's publishing and draining: what the agent's loop will do. Returns samples taken.
std::uint64_t tick(DdsLink& link, Outgoing& out, std::uint16_t id, std::uint64_t i) {
  const double t = 0.001 * static_cast<double>(i);
  out.pose.agent_id = id;
  out.pose.time_s = t;
  out.pose.x_m = t;
  out.status.agent_id = id;
  out.status.time_s = t;
  out.status.loop_overruns = static_cast<std::uint32_t>(i);
  out.sample.source_id = id;
  out.sample.time_s = t;
  out.sample.hold_s = 0.001;
  out.tile.source_id = id;
  out.tile.tile_col = static_cast<std::int32_t>(i % 4);
  out.tile.counts[i % dfcov_msg_kTileCells] = static_cast<std::uint16_t>(i);
  out.claim.source_id = id;
  out.claim.active = (i % 2) == 0;
  std::uint64_t failures = 0;
  failures += link.publish(out.pose) != Status::ok;
  failures += link.publish(out.status) != Status::ok;
  failures += link.publish(out.sample) != Status::ok;
  if (i % 5 == 0) failures += link.publish(out.tile) != Status::ok;
  failures += link.publish(out.claim) != Status::ok;

  std::uint64_t taken = failures * 1000000u;  // a failed publish spoils the count visibly
  dfcov_msg_AgentPose pose;
  dfcov_msg_AgentStatus status;
  dfcov_msg_CoverageSample sample;
  dfcov_msg_CoverageTile tile;
  dfcov_msg_WaypointClaim claim;
  while (link.take(pose)) ++taken;
  while (link.take(status)) ++taken;
  while (link.take(sample)) ++taken;
  while (link.take(tile)) ++taken;
  while (link.take(claim)) ++taken;
  return taken;
}

void loop_thread_never_allocates(void** /*state*/) {
  auto one = std::make_unique<DdsLink>();
  auto two = std::make_unique<DdsLink>();
  auto out_one = std::make_unique<Outgoing>();
  assert_int_equal(static_cast<int>(one->start(config_for(1))), static_cast<int>(Status::ok));
  assert_int_equal(static_cast<int>(two->start(config_for(2))), static_cast<int>(Status::ok));

  std::atomic<bool> stop{false};
  std::thread peer([&] {
    Outgoing out_two;
    for (std::uint64_t i = 0; !stop.load(); ++i) {
      (void)tick(*two, out_two, 2, i);
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });

  // Discovery first, so that the armed loop sees real traffic.
  std::uint64_t warm = 0;
  std::uint64_t warm_i = 0;
  assert_true(dfcov::test::wait_until([&] { return warm > 0; },
                                      [&] { warm += tick(*one, *out_one, 1, warm_i++); }));

  const auto received_before = one->counters(Topic::agent_pose).received;
  const auto written_before = one->counters(Topic::agent_pose).written;
  std::uint64_t taken = 0;
  dfcov::test::thread_alloc::arm();
  for (std::uint64_t i = 0; i < DFCOV_DDS_LOOP_ITERATIONS; ++i) {
    taken += tick(*one, *out_one, 1, warm_i + i);
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  dfcov::test::thread_alloc::disarm();
  const std::size_t allocations = dfcov::test::thread_alloc::allocations();
  const std::size_t deallocations = dfcov::test::thread_alloc::deallocations();

  stop.store(true);
  peer.join();
  const auto pose_one = one->counters(Topic::agent_pose);
  const auto tile_two = two->counters(Topic::coverage_tile);
  std::printf("counting by %s: %zu allocations, %zu releases on the loop thread over %d iterations\n",
              dfcov::test::thread_alloc::mechanism(), allocations, deallocations, DFCOV_DDS_LOOP_ITERATIONS);
  std::printf("agent 1 took %llu samples; poses written %llu, received %llu; agent 2 tiles received %llu\n",
              static_cast<unsigned long long>(taken), static_cast<unsigned long long>(pose_one.written - written_before),
              static_cast<unsigned long long>(pose_one.received - received_before),
              static_cast<unsigned long long>(tile_two.received));
  one->stop();
  two->stop();

  assert_int_equal(allocations, 0);
  assert_int_equal(deallocations, 0);
  assert_true(taken > 0 && taken < 1000000u);
  assert_true(pose_one.received - received_before > 0);
  assert_true(pose_one.written - written_before > 0);
  assert_true(tile_two.received > 0);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(loop_thread_never_allocates),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
