// Two DdsLinks over Cyclone on the loopback configuration (CYCLONEDDS_URI set by ctest):
//  - what agent 1 publishes (pose, tile with its occupied bits, claim, descriptor, connectivity
//    state) reaches agent 2 field by field;
//  - a mission written reliable + transient-local before a late joiner starts still reaches it,
//    and 300 missions (more than any instance limit) all reach a live agent, a late one only
//    the newest few, the last among them;
//  - a full inbox drops its oldest sample and counts it;
//  - wait_arrival() wakes for a `wake_on` topic and not for others, and a SimClock in the
//    inbox always has the MocapPose written before it there too (the link's round order);
//  - a ProximityScan reaches only the agent it is about, "no return" (+inf) intact;
//  - a second writer of a held id (a twin robot, an impostor of our own id) is counted once,
//    and a robot that restarts (new participant) takes its id over without a report;
//  - a flood of made-up agent ids from a foreign participant fills at most the reader's
//    instance limit (resource_limits.hpp) and the rest is refused and counted.
// Every wait is bounded (dds_test_support.hpp); nothing is asserted about wall-clock time.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <memory>
#include <thread>

#include "dds_test_support.hpp"
#include "dfcov/dds/dds_link.hpp"
#include "dfcov/dds/detail/channel.hpp"
#include "dfcov/dds/partitions.hpp"
#include "dfcov/dds/resource_limits.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Status;
using dfcov::dds::DdsLink;
using dfcov::dds::LinkConfig;
using dfcov::dds::Topic;
using dfcov::dds::topic_mask;
using dfcov::test::wait_until;

// sensor_targets: the robots a publisher of sensor data writes to (agents 1 and 2 by default).
std::unique_ptr<DdsLink> started_link(std::uint16_t agent_id, dfcov::dds::TopicMask publishes,
                                      dfcov::dds::TopicMask subscribes, dfcov::dds::TopicMask wake_on = 0,
                                      std::initializer_list<std::uint16_t> sensor_targets = {1, 2},
                                      bool own_sensor_data_only = true) {
  auto link = std::make_unique<DdsLink>();
  LinkConfig config;
  config.agent_id = agent_id;
  config.domain_id = dfcov::test::private_domain_id();
  config.publishes = publishes;
  config.subscribes = subscribes;
  config.wake_on = wake_on;
  config.own_sensor_data_only = own_sensor_data_only;
  for (const std::uint16_t id : sensor_targets) assert_true(config.add_sensor_target(id));
  const Status status = link->start(config);
  if (status != Status::ok) {
    std::printf("start(agent %u): %s, dds error %d\n", agent_id, dfcov::status_name(status),
                static_cast<int>(link->last_dds_error()));
  }
  assert_int_equal(static_cast<int>(status), static_cast<int>(Status::ok));
  return link;
}

dfcov_msg_AdfParams adf_params(double seed) {
  dfcov_msg_AdfParams p{};
  p.kind = 1;
  p.amplitude = 3.25 + seed;
  p.sigma_x_m = 1.125 + seed;
  p.sigma_y_m = 0.875 + seed;
  p.fov_slope_per_m = 2.5 + seed;
  p.fov_angle_rad = 1.0471975511965976 + seed;
  p.radius_m = 4.75 + seed;
  p.window_sigmas = 3.5 + seed;
  return p;
}

void assert_same_adf(const dfcov_msg_AdfParams& a, const dfcov_msg_AdfParams& b) {
  assert_int_equal(a.kind, b.kind);
  assert_true(a.amplitude == b.amplitude);
  assert_true(a.sigma_x_m == b.sigma_x_m);
  assert_true(a.sigma_y_m == b.sigma_y_m);
  assert_true(a.fov_slope_per_m == b.fov_slope_per_m);
  assert_true(a.fov_angle_rad == b.fov_angle_rad);
  assert_true(a.radius_m == b.radius_m);
  assert_true(a.window_sigmas == b.window_sigmas);
}

void published_messages_arrive_intact(void** /*state*/) {
  const auto kinds = topic_mask(Topic::agent_pose, Topic::coverage_tile, Topic::waypoint_claim,
                                Topic::agent_descriptor, Topic::connectivity_state);
  auto sender = started_link(1, kinds, 0);
  auto receiver = started_link(2, 0, kinds);

  dfcov_msg_AgentPose pose{};
  pose.agent_id = 1;
  pose.time_s = 12.345678901234;
  pose.x_m = -3.0625;
  pose.y_m = 17.5e-3;
  pose.theta_rad = -2.9;
  pose.mode = 2;

  dfcov_msg_CoverageTile tile{};
  tile.source_id = 1;
  tile.time_s = 12.3;
  tile.tile_col = 3;
  tile.tile_row = -1;
  tile.coverage_per_count = 3.0518509475997192e-05;
  for (std::size_t i = 0; i < dfcov_msg_kTileCells; ++i) tile.counts[i] = static_cast<std::uint16_t>(i * 257u + 11u);
  tile.counts[dfcov_msg_kTileCells - 1] = 65535;
  tile.occupied[0] = 0x8000000000000001ull;
  tile.occupied[1] = 0x0123456789abcdefull;
  tile.occupied[3] = 0xfedcba9876543210ull;

  dfcov_msg_WaypointClaim claim{};
  claim.source_id = 1;
  claim.time_s = 11.0;
  claim.x_m = 20.2;
  claim.y_m = -0.4;
  claim.active = true;

  dfcov_msg_AgentDescriptor descriptor{};
  descriptor.agent_id = 1;
  descriptor.adf = adf_params(0.0);
  descriptor.dynamics = 1;
  descriptor.max_speed_mps = 0.75;
  descriptor.max_turn_radps = 1.5;
  descriptor.collision_radius_m = 0.5;
  descriptor.comms_radius_m = 30.0;

  // Every number distinct and none exactly representable in fewer bits, so a swapped or
  // truncated member shows.
  dfcov_msg_ConnectivityState connectivity{};
  connectivity.source_id = 1;
  connectivity.time_s = 12.3125;
  connectivity.x_m = -4.1;
  connectivity.y_m = 29.9;
  connectivity.state.x = -1.7320508075688772;
  connectivity.state.z_mean = 1.0e-7;
  connectivity.state.w_mean = -0.3;
  connectivity.state.z_square = 0.9321;
  connectivity.state.w_square = 2.5e3;

  dfcov_msg_AgentPose got_pose{};
  dfcov_msg_CoverageTile got_tile{};
  dfcov_msg_WaypointClaim got_claim{};
  dfcov_msg_AgentDescriptor got_descriptor{};
  dfcov_msg_ConnectivityState got_connectivity{};
  bool have_pose = false, have_tile = false, have_claim = false, have_descriptor = false;
  bool have_connectivity = false;
  // Best-effort poses sent before discovery are lost: keep publishing until all have arrived.
  const bool all = wait_until(
      [&] {
        have_pose = receiver->take(got_pose) || have_pose;
        have_tile = receiver->take(got_tile) || have_tile;
        have_claim = receiver->take(got_claim) || have_claim;
        have_descriptor = receiver->take(got_descriptor) || have_descriptor;
        have_connectivity = receiver->take(got_connectivity) || have_connectivity;
        return have_pose && have_tile && have_claim && have_descriptor && have_connectivity;
      },
      [&] {
        assert_int_equal(static_cast<int>(sender->publish(pose)), static_cast<int>(Status::ok));
        assert_int_equal(static_cast<int>(sender->publish(tile)), static_cast<int>(Status::ok));
        assert_int_equal(static_cast<int>(sender->publish(claim)), static_cast<int>(Status::ok));
        assert_int_equal(static_cast<int>(sender->publish(descriptor)), static_cast<int>(Status::ok));
        assert_int_equal(static_cast<int>(sender->publish(connectivity)), static_cast<int>(Status::ok));
      });
  assert_true(have_pose);
  assert_true(have_tile);
  assert_true(have_claim);
  assert_true(have_descriptor);
  assert_true(have_connectivity);
  assert_true(all);

  assert_int_equal(got_pose.agent_id, 1);
  assert_true(got_pose.time_s == pose.time_s);
  assert_true(got_pose.x_m == pose.x_m);
  assert_true(got_pose.y_m == pose.y_m);
  assert_true(got_pose.theta_rad == pose.theta_rad);
  assert_int_equal(got_pose.mode, 2);

  assert_int_equal(got_tile.source_id, 1);
  assert_true(got_tile.time_s == tile.time_s);
  assert_int_equal(got_tile.tile_col, 3);
  assert_int_equal(got_tile.tile_row, -1);
  assert_true(got_tile.coverage_per_count == tile.coverage_per_count);
  for (std::size_t i = 0; i < dfcov_msg_kTileCells; ++i) assert_int_equal(got_tile.counts[i], tile.counts[i]);
  for (std::size_t w = 0; w < dfcov_msg_kTileOccupiedWords; ++w) assert_true(got_tile.occupied[w] == tile.occupied[w]);

  assert_int_equal(got_claim.source_id, 1);
  assert_true(got_claim.time_s == claim.time_s);
  assert_true(got_claim.x_m == claim.x_m);
  assert_true(got_claim.y_m == claim.y_m);
  assert_true(got_claim.active);

  assert_int_equal(got_descriptor.agent_id, 1);
  assert_same_adf(got_descriptor.adf, descriptor.adf);
  assert_int_equal(got_descriptor.dynamics, 1);
  assert_true(got_descriptor.max_speed_mps == descriptor.max_speed_mps);
  assert_true(got_descriptor.max_turn_radps == descriptor.max_turn_radps);
  assert_true(got_descriptor.collision_radius_m == descriptor.collision_radius_m);
  assert_true(got_descriptor.comms_radius_m == descriptor.comms_radius_m);

  assert_int_equal(got_connectivity.source_id, 1);
  assert_true(got_connectivity.time_s == connectivity.time_s);
  assert_true(got_connectivity.x_m == connectivity.x_m);
  assert_true(got_connectivity.y_m == connectivity.y_m);
  assert_true(got_connectivity.state.x == connectivity.state.x);
  assert_true(got_connectivity.state.z_mean == connectivity.state.z_mean);
  assert_true(got_connectivity.state.w_mean == connectivity.state.w_mean);
  assert_true(got_connectivity.state.z_square == connectivity.state.z_square);
  assert_true(got_connectivity.state.w_square == connectivity.state.w_square);

  // Counters agree with what happened on both sides.
  assert_true(sender->counters(Topic::agent_pose).written >= 1);
  assert_int_equal(sender->counters(Topic::agent_pose).write_failed, 0);
  assert_true(receiver->counters(Topic::coverage_tile).received >= 1);
  assert_int_equal(receiver->counters(Topic::coverage_tile).rejected, 0);
  // The sender neither subscribed nor hears itself.
  assert_false(sender->take(got_pose));

  // A link writes only its own agent's instance of an own-keyed topic.
  pose.agent_id = 7;
  assert_int_equal(static_cast<int>(sender->publish(pose)), static_cast<int>(Status::invalid_argument));
  connectivity.source_id = 7;
  assert_int_equal(static_cast<int>(sender->publish(connectivity)), static_cast<int>(Status::invalid_argument));
  // ...and only the topics it was started with.
  dfcov_msg_AgentStatus status{};
  status.agent_id = 1;
  assert_int_equal(static_cast<int>(sender->publish(status)), static_cast<int>(Status::not_configured));
  sender->stop();
  receiver->stop();
}

dfcov_msg_Mission mission_with_id(std::uint32_t id) {
  dfcov_msg_Mission m{};
  m.mission_id = id;
  m.task_kind = 4;
  m.uniform_level = 1.25;
  m.density_source = 1;
  m.sinusoid_amplitude = 0.5;
  m.sinusoid_wavenumber_per_m = 0.3;
  m.sinusoid_offset = 1.0;
  m.target_count = 2;
  m.targets[0].x_m = 5.5;
  m.targets[0].y_m = -6.5;
  m.targets[0].descriptor = adf_params(0.5);
  m.targets[1].x_m = 15.5;
  m.targets[1].y_m = 16.5;
  m.targets[1].descriptor = adf_params(1.5);
  m.required_coverage = 40.0;
  m.decay_rate_per_s = -0.01;
  m.error_kind = 1;
  m.relative_offset = 0.25;
  m.penalty_exponent = 4;
  m.gain_coverage = 2.0;
  m.gain_collision = 3.0;
  m.gain_waypoint = 0.5;
  m.origin_x_m = -50.0;
  m.origin_y_m = -40.0;
  m.cell_m = 0.4;
  m.cols = 250;
  m.rows = 200;
  m.density_tile_count = 208;
  return m;
}

void late_joiner_receives_the_mission(void** /*state*/) {
  auto launcher = started_link(0, topic_mask(Topic::mission), 0);
  const dfcov_msg_Mission mission = mission_with_id(42);
  assert_int_equal(static_cast<int>(launcher->publish(mission)), static_cast<int>(Status::ok));
  // Written into Cyclone (the launcher's writer history) before the agent exists.
  assert_true(wait_until([&] { return launcher->counters(Topic::mission).written == 1; }, [] {}));

  auto agent = started_link(5, 0, topic_mask(Topic::mission));
  dfcov_msg_Mission got{};
  assert_true(wait_until([&] { return agent->take(got); }, [] {}));
  assert_int_equal(got.mission_id, 42);
  assert_int_equal(got.task_kind, 4);
  assert_true(got.uniform_level == mission.uniform_level);
  assert_int_equal(got.density_source, 1);
  assert_true(got.sinusoid_amplitude == mission.sinusoid_amplitude);
  assert_true(got.sinusoid_wavenumber_per_m == mission.sinusoid_wavenumber_per_m);
  assert_true(got.sinusoid_offset == mission.sinusoid_offset);
  assert_int_equal(got.target_count, 2);
  for (int t = 0; t < 2; ++t) {
    assert_true(got.targets[t].x_m == mission.targets[t].x_m);
    assert_true(got.targets[t].y_m == mission.targets[t].y_m);
    assert_same_adf(got.targets[t].descriptor, mission.targets[t].descriptor);
  }
  assert_true(got.required_coverage == mission.required_coverage);
  assert_true(got.decay_rate_per_s == mission.decay_rate_per_s);
  assert_int_equal(got.error_kind, 1);
  assert_true(got.relative_offset == mission.relative_offset);
  assert_int_equal(got.penalty_exponent, 4);
  assert_true(got.gain_coverage == mission.gain_coverage);
  assert_true(got.gain_collision == mission.gain_collision);
  assert_true(got.gain_waypoint == mission.gain_waypoint);
  assert_true(got.origin_x_m == mission.origin_x_m);
  assert_true(got.origin_y_m == mission.origin_y_m);
  assert_true(got.cell_m == mission.cell_m);
  assert_int_equal(got.cols, 250);
  assert_int_equal(got.rows, 200);
  assert_int_equal(got.density_tile_count, 208);
  // Exactly one mission instance was ever written.
  assert_false(agent->take(got));
  assert_int_equal(agent->counters(Topic::mission).received, 1);
  agent->stop();
  launcher->stop();
}

// A launcher that retasks for a long time: more missions than a keyed topic's reader could hold
// instances for. A live agent hears every one and refuses none; a late joiner gets only the
// writer's bounded history (Mission has no key), and its newest is the last mission.
void missions_beyond_any_instance_limit_keep_flowing(void** /*state*/) {
  constexpr std::uint32_t kMissions = 300;
  auto live = started_link(5, 0, topic_mask(Topic::mission));
  auto launcher = started_link(0, topic_mask(Topic::mission), 0);
  dfcov_msg_Mission got{};
  std::uint32_t newest = 0;
  std::uint64_t taken = 0;
  const auto drain = [&](DdsLink& link) {
    while (link.take(got)) {
      newest = std::max(newest, got.mission_id);
      ++taken;
    }
  };
  // A probe first, so that everything after it is delivered live.
  assert_int_equal(static_cast<int>(launcher->publish(mission_with_id(1))), static_cast<int>(Status::ok));
  assert_true(wait_until([&] { return live->take(got); }, [] {}));
  for (std::uint32_t id = 2; id <= kMissions; ++id) {
    const std::uint64_t received = live->counters(Topic::mission).received;
    assert_int_equal(static_cast<int>(launcher->publish(mission_with_id(id))), static_cast<int>(Status::ok));
    assert_true(wait_until([&] { return live->counters(Topic::mission).received == received + 1; }, [] {}));
    drain(*live);
  }
  assert_int_equal(newest, kMissions);
  assert_int_equal(live->counters(Topic::mission).limit_rejected, 0);

  auto late = started_link(6, 0, topic_mask(Topic::mission));
  newest = 0;
  taken = 0;
  assert_true(wait_until([&] { return late->counters(Topic::mission).received > 0; }, [] {}));
  // Historical data arrives as one burst; give it a moment, then read what came.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  drain(*late);
  assert_int_equal(newest, kMissions);
  assert_true(late->counters(Topic::mission).received <= 16);
  assert_int_equal(late->counters(Topic::mission).limit_rejected, 0);
  late->stop();
  launcher->stop();
  live->stop();
}

void full_inbox_drops_the_oldest_and_counts(void** /*state*/) {
  using Inbox = dfcov::dds::MessageTraits<dfcov_msg_Mission>;
  constexpr std::uint32_t kSent = 10;
  static_assert(Inbox::kInboxDepth < kSent, "the test must overflow the inbox");
  auto agent = started_link(5, 0, topic_mask(Topic::mission));
  auto launcher = started_link(0, topic_mask(Topic::mission), 0);

  // One probe first (reliable and transient-local: it arrives exactly once, matched or not),
  // so that everything after it is delivered live, in the order written.
  dfcov_msg_Mission got{};
  assert_int_equal(static_cast<int>(launcher->publish(mission_with_id(1000))), static_cast<int>(Status::ok));
  assert_true(wait_until([&] { return agent->take(got); }, [] {}));
  assert_int_equal(got.mission_id, 1000);
  const auto before = agent->counters(Topic::mission);
  assert_int_equal(before.inbox_dropped, 0);

  // The agent's loop does not drain while ten distinct missions arrive.
  for (std::uint32_t id = 1; id <= kSent; ++id) {
    const std::uint64_t written = launcher->counters(Topic::mission).written;
    assert_int_equal(static_cast<int>(launcher->publish(mission_with_id(id))), static_cast<int>(Status::ok));
    assert_true(wait_until([&] { return launcher->counters(Topic::mission).written == written + 1; }, [] {}));
  }
  assert_true(wait_until([&] { return agent->counters(Topic::mission).received == before.received + kSent; }, [] {}));

  const auto after = agent->counters(Topic::mission);
  assert_int_equal(after.inbox_dropped, kSent - Inbox::kInboxDepth);
  assert_int_equal(agent->pending<dfcov_msg_Mission>(), Inbox::kInboxDepth);
  // What is left is the newest, oldest of them first.
  for (std::uint32_t id = kSent - Inbox::kInboxDepth + 1; id <= kSent; ++id) {
    assert_true(agent->take(got));
    assert_int_equal(got.mission_id, id);
    assert_true(got.cell_m == 0.4);
  }
  assert_false(agent->take(got));
  agent->stop();
  launcher->stop();
}

// The lockstep agent's view: it sleeps in wait_arrival() until a clock is there, and must find
// that step's fix with it.
void arrival_wakes_for_the_clock_with_its_fix_delivered_first(void** /*state*/) {
  auto world = started_link(0, topic_mask(Topic::sim_clock, Topic::mocap_pose, Topic::agent_pose), 0);
  auto agent = started_link(1, 0, topic_mask(Topic::sim_clock, Topic::mocap_pose, Topic::agent_pose),
                            topic_mask(Topic::sim_clock));
  // Matched once a pose gets through (the pose topic does not wake the agent).
  dfcov_msg_AgentPose pose{};
  pose.agent_id = 0;
  const std::uint64_t arrivals_before = agent->arrivals();
  bool matched = wait_until([&] { return agent->pending<dfcov_msg_AgentPose>() > 0; },
                            [&] { (void)world->publish(pose); });
  assert_true(matched);
  assert_int_equal(agent->arrivals(), arrivals_before);
  assert_false(agent->wait_arrival(agent->arrivals(), 50'000'000));  // nothing it waits for
  while (agent->take(pose)) {
  }

  constexpr std::uint64_t kSteps = 200;
  std::uint64_t clocks = 0;
  std::uint64_t clocks_without_fix = 0;
  for (std::uint64_t step = 1; step <= kSteps; ++step) {
    world->hold_wakes();
    (void)world->publish(dfcov_msg_MocapPose{1, 0.05 * step, 1.0, 2.0, 0.5});
    (void)world->publish(dfcov_msg_SimClock{0, step, 0.05 * step, 0.05, 0, 0});
    world->release_wakes();
    dfcov_msg_SimClock clock{};
    bool got = false;
    for (int waits = 0; waits < 40 && !got; ++waits) {
      const std::uint64_t seen = agent->arrivals();
      got = agent->take(clock);
      if (!got) (void)agent->wait_arrival(seen, 200'000'000);
    }
    if (!got) continue;  // best effort: a lost clock is allowed, a clock before its fix is not
    ++clocks;
    dfcov_msg_MocapPose fix{};
    bool have_fix = false;
    while (agent->take(fix)) have_fix = have_fix || fix.time_s == clock.time_s;
    if (!have_fix) ++clocks_without_fix;
  }
  std::printf("%llu of %llu clocks arrived; %llu without their fix\n", static_cast<unsigned long long>(clocks),
              static_cast<unsigned long long>(kSteps), static_cast<unsigned long long>(clocks_without_fix));
  assert_true(clocks >= kSteps * 9 / 10);
  assert_int_equal(clocks_without_fix, 0);
  agent->stop();
  world->stop();
}

// A reader outside io_wakes_on does not wake the I/O thread: its samples wait for the next
// round, and the round a clock wakes delivers them with it. Two agents hear the same 20 poses,
// 2 ms apart; the one that wakes on everything (the default) wakes for most of them.
void a_topic_that_wakes_nobody_waits_for_the_next_round(void** /*state*/) {
  auto world = started_link(0, topic_mask(Topic::sim_clock, Topic::agent_pose), 0);
  auto lazy = std::make_unique<DdsLink>();
  LinkConfig config;
  config.agent_id = 1;
  config.domain_id = dfcov::test::private_domain_id();
  config.subscribes = topic_mask(Topic::sim_clock, Topic::agent_pose);
  config.wake_on = topic_mask(Topic::sim_clock);
  config.io_wakes_on = config.wake_on;
  assert_int_equal(static_cast<int>(lazy->start(config)), 0);
  auto eager = started_link(2, 0, topic_mask(Topic::sim_clock, Topic::agent_pose), topic_mask(Topic::sim_clock));
  std::uint64_t step = 0;
  auto clock_reaches_both = [&] {
    ++step;
    const std::uint64_t lazy_seen = lazy->arrivals();
    const std::uint64_t eager_seen = eager->arrivals();
    (void)world->publish(dfcov_msg_SimClock{0, step, 0.05 * static_cast<double>(step), 0.05, 0, 0});
    return lazy->wait_arrival(lazy_seen, 500'000'000) && eager->wait_arrival(eager_seen, 500'000'000);
  };
  // Matched: a clock reaches both, and a pose does (the lazy link's after the next clock).
  dfcov_msg_AgentPose pose{};
  pose.agent_id = 0;
  assert_true(wait_until([&] { return clock_reaches_both(); }, [] {}));
  assert_true(wait_until([&] { return eager->pending<dfcov_msg_AgentPose>() > 0; }, [&] { (void)world->publish(pose); }));
  assert_true(clock_reaches_both());
  dfcov_msg_SimClock clock{};
  while (lazy->take(clock) || lazy->take(pose) || eager->take(clock) || eager->take(pose)) {
  }

  constexpr int kPoses = 20;
  const std::uint64_t lazy_wakeups = lazy->io_wakeups();
  const std::uint64_t eager_wakeups = eager->io_wakeups();
  for (int i = 1; i <= kPoses; ++i) {
    pose.time_s = i;
    assert_int_equal(static_cast<int>(world->publish(pose)), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const std::uint64_t lazy_woke = lazy->io_wakeups() - lazy_wakeups;
  const std::uint64_t eager_woke = eager->io_wakeups() - eager_wakeups;
  assert_true(clock_reaches_both());
  double lazy_newest_s = 0.0;
  while (lazy->take(pose)) lazy_newest_s = std::max(lazy_newest_s, pose.time_s);
  std::printf("I/O wake-ups for %d poses: %llu (wakes on the clock only), %llu (on everything); newest pose "
              "after the clock %.0f\n",
              kPoses, static_cast<unsigned long long>(lazy_woke), static_cast<unsigned long long>(eager_woke),
              lazy_newest_s);
  // The lazy link's only wake-up in those 50 ms can be its 100 ms idle timeout.
  assert_true(lazy_woke <= 1);
  assert_true(eager_woke >= kPoses / 2);
  assert_true(lazy_newest_s == kPoses);
  lazy->stop();
  eager->stop();
  world->stop();
}

// The simulator's sweep reaches its agent only, with "no return" (+inf) and the maximum range
// as they were written. Another agent's sweep is not even sent to it (its sensor partition),
// while a reader of every agent's sensor data (the simulator's tools) gets both.
void a_scan_reaches_its_agent_with_no_return_intact(void** /*state*/) {
  auto world = started_link(0, topic_mask(Topic::proximity_scan), 0);
  auto agent = started_link(1, 0, topic_mask(Topic::proximity_scan));
  auto monitor = started_link(7, 0, topic_mask(Topic::proximity_scan), 0, {}, false);
  dfcov_msg_ProximityScan scan{};
  scan.agent_id = 1;
  scan.time_s = 3.05;
  scan.max_range_m = 4.7f;
  scan.count = 3;
  scan.ranges_m[0] = 1.25f;
  scan.ranges_m[1] = std::numeric_limits<float>::infinity();
  scan.ranges_m[2] = 4.7f;
  scan.bearings_rad[1] = 2.0943952f;
  scan.bearings_rad[2] = -2.0943952f;
  dfcov_msg_ProximityScan other = scan;
  other.agent_id = 2;
  dfcov_msg_ProximityScan got{};
  // Best effort: keep sending until one arrives (the first ones may precede discovery).
  const bool arrived = wait_until([&] { return agent->take(got); }, [&] {
    (void)world->publish(other);
    (void)world->publish(scan);
  });
  assert_true(arrived);
  assert_int_equal(got.agent_id, 1);
  assert_true(got.time_s == scan.time_s);
  assert_true(got.max_range_m == 4.7f);
  assert_int_equal(got.count, 3);
  assert_true(got.ranges_m[0] == 1.25f);
  assert_true(std::isinf(got.ranges_m[1]) && got.ranges_m[1] > 0.0f);
  assert_true(got.ranges_m[2] == 4.7f);
  assert_true(got.bearings_rad[1] == scan.bearings_rad[1]);
  assert_true(got.bearings_rad[2] == scan.bearings_rad[2]);
  bool monitor_heard_1 = false;
  bool monitor_heard_2 = false;
  assert_true(wait_until([&] { return monitor_heard_1 && monitor_heard_2; }, [&] {
    (void)world->publish(other);
    (void)world->publish(scan);
    dfcov_msg_ProximityScan seen{};
    while (monitor->take(seen)) {
      monitor_heard_1 = monitor_heard_1 || seen.agent_id == 1;
      monitor_heard_2 = monitor_heard_2 || seen.agent_id == 2;
    }
  }));
  while (agent->take(got)) assert_int_equal(got.agent_id, 1);
  const auto agent_counters = agent->counters(Topic::proximity_scan);
  assert_true(agent_counters.received >= 2);
  assert_int_equal(agent_counters.ignored, 0);  // agent 2's sweeps never reached it
  assert_int_equal(monitor->counters(Topic::proximity_scan).ignored, 0);

  // Sensor data for a robot the world was not told about is refused, not sent to nobody.
  dfcov_msg_ProximityScan stranger = scan;
  stranger.agent_id = 3;
  assert_int_equal(static_cast<int>(world->publish(stranger)), static_cast<int>(Status::invalid_argument));
  monitor->stop();
  agent->stop();
  world->stop();
}

// A sensor writer per robot: the config lists each robot once, and start() refuses a count
// beyond its array.
void sensor_targets_are_listed_once_and_bounded(void** /*state*/) {
  LinkConfig config;
  assert_true(config.add_sensor_target(4));
  assert_false(config.add_sensor_target(4));
  for (std::uint16_t id = 100; config.sensor_target_count < config.sensor_targets.size(); ++id) {
    assert_true(config.add_sensor_target(id));
  }
  assert_false(config.add_sensor_target(9));
  config.publishes = topic_mask(Topic::mocap_pose);
  config.domain_id = dfcov::test::private_domain_id();
  config.sensor_target_count = config.sensor_targets.size() + 1;
  DdsLink link;
  assert_int_equal(static_cast<int>(link.start(config)), static_cast<int>(Status::invalid_argument));
}

// Publishes poses of `id` from `link` until `done()` or the wait limit; true when done.
template <typename Done>
bool publish_poses_until(DdsLink& link, std::uint16_t id, Done done) {
  dfcov_msg_AgentPose pose{};
  pose.agent_id = id;
  return wait_until(done, [&] {
    pose.time_s += 0.01;
    (void)link.publish(pose);
  });
}

// Drains the observer's pose inbox; true when a pose of `id` was in it.
bool heard_pose_of(DdsLink& observer, std::uint16_t id) {
  bool heard = false;
  dfcov_msg_AgentPose got{};
  while (observer.take(got)) heard = heard || got.agent_id == id;
  return heard;
}

void two_writers_for_one_id_are_reported_and_a_restart_is_not(void** /*state*/) {
  const auto poses = topic_mask(Topic::agent_pose);
  auto observer = started_link(1, poses, poses);
  auto real2 = started_link(2, poses, 0);
  assert_true(publish_poses_until(*real2, 2, [&] { return heard_pose_of(*observer, 2); }));
  assert_int_equal(observer->id_conflicts(), 0);

  // A second robot configured with id 2, while the first is still there.
  auto twin2 = started_link(2, poses, 0);
  assert_true(publish_poses_until(*twin2, 2, [&] { return observer->id_conflicts() > 0; }));
  assert_int_equal(observer->id_conflicts(), 1);
  assert_int_equal(observer->last_conflict_id(), 2);
  // The holder keeps speaking: nothing new.
  assert_true(publish_poses_until(*real2, 2, [&] { return heard_pose_of(*observer, 2); }));
  assert_int_equal(observer->id_conflicts(), 1);

  // Someone publishing under the observer's own id.
  auto impostor = started_link(1, poses, 0);
  assert_true(publish_poses_until(*impostor, 1, [&] { return observer->id_conflicts() > 1; }));
  assert_int_equal(observer->id_conflicts(), 2);
  assert_int_equal(observer->last_conflict_id(), 1);

  // A robot that stops and starts again comes back with a new writer: a take-over.
  auto real3 = started_link(3, poses, 0);
  assert_true(publish_poses_until(*real3, 3, [&] { return heard_pose_of(*observer, 3); }));
  real3->stop();
  real3.reset();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // its writer leaves the network
  auto restarted3 = started_link(3, poses, 0);
  assert_true(publish_poses_until(*restarted3, 3, [&] { return heard_pose_of(*observer, 3); }));
  assert_int_equal(observer->id_conflicts(), 2);
  assert_int_equal(observer->last_conflict_id(), 1);

  for (auto* link : {restarted3.get(), impostor.get(), twin2.get(), real2.get(), observer.get()}) link->stop();
}

void a_flood_of_made_up_ids_is_bounded(void** /*state*/) {
  const auto poses = topic_mask(Topic::agent_pose);
  auto observer = started_link(1, 0, poses);
  // A participant of its own, built from the IDL alone, as anyone on the network could.
  const dds_entity_t participant = dds_create_participant(dfcov::test::private_domain_id(), nullptr, nullptr);
  assert_true(participant > 0);
  dds_qos_t* qos = dfcov::dds::detail::make_topic_qos(Topic::agent_pose);
  const dds_entity_t topic = dds_create_topic(participant, &dfcov_msg_AgentPose_desc,
                                              dfcov::dds::topic_name(Topic::agent_pose), qos, nullptr);
  assert_true(topic > 0);
  dds_qos_t* publisher_qos = dds_create_qos();
  const std::string partition = dfcov::dds::agent_partition(2);
  const char* partitions[] = {partition.c_str()};
  dds_qset_partition(publisher_qos, 1, partitions);
  const dds_entity_t publisher = dds_create_publisher(participant, publisher_qos, nullptr);
  const dds_entity_t writer = dds_create_writer(publisher, topic, qos, nullptr);
  dds_delete_qos(publisher_qos);
  dds_delete_qos(qos);
  assert_true(writer > 0);
  // Wait until the observer's reader is matched, then one pose for each of 3 × the limit ids.
  assert_true(wait_until(
      [&] {
        dds_publication_matched_status_t m{};
        return dds_get_publication_matched_status(writer, &m) == DDS_RETCODE_OK && m.current_count > 0;
      },
      [] {}));
  constexpr std::int32_t kIds = 3 * dfcov::dds::kMaxAgentInstances;
  for (std::int32_t i = 0; i < kIds; ++i) {
    dfcov_msg_AgentPose p{};
    p.agent_id = static_cast<std::uint16_t>(1000 + i);
    p.time_s = 1.0;
    assert_int_equal(dds_write(writer, &p), DDS_RETCODE_OK);
    if (i % 64 == 63) std::this_thread::sleep_for(std::chrono::milliseconds(5));  // loopback, best effort
  }
  const auto refused = [&] { return observer->counters(Topic::agent_pose).limit_rejected; };
  assert_true(wait_until([&] { return refused() >= static_cast<std::uint64_t>(kIds - dfcov::dds::kMaxAgentInstances); },
                         [] {}));
  // Every one that got in was dropped anyway (wrong partition for its id), none beyond the limit.
  const dfcov::dds::TopicCounters c = observer->counters(Topic::agent_pose);
  assert_true(c.wrong_partition <= static_cast<std::uint64_t>(dfcov::dds::kMaxAgentInstances));
  assert_int_equal(c.received, 0);
  assert_true(c.wrong_partition + c.limit_rejected <= static_cast<std::uint64_t>(kIds));
  dds_delete(participant);
  observer->stop();
}

void mailbox_keeps_the_newest_in_order(void** /*state*/) {
  dfcov::dds::Mailbox<int, 3> box;
  // A loop at a real-time priority never waits behind a preempted I/O thread.
  assert_true(box.lock_inherits_priority());
  int out = 0;
  assert_false(box.pop(out));
  assert_false(box.push(1));
  assert_false(box.push(2));
  assert_false(box.push(3));
  assert_true(box.push(4));  // 1 dropped
  assert_true(box.push(5));  // 2 dropped
  assert_int_equal(box.size(), 3);
  for (int expected = 3; expected <= 5; ++expected) {
    assert_true(box.pop(out));
    assert_int_equal(out, expected);
  }
  assert_false(box.pop(out));
  dfcov::dds::Mailbox<int, 1> latest;
  assert_false(latest.push(7));
  assert_true(latest.push(8));
  assert_true(latest.pop(out));
  assert_int_equal(out, 8);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(published_messages_arrive_intact),
      cmocka_unit_test(late_joiner_receives_the_mission),
      cmocka_unit_test(missions_beyond_any_instance_limit_keep_flowing),
      cmocka_unit_test(full_inbox_drops_the_oldest_and_counts),
      cmocka_unit_test(arrival_wakes_for_the_clock_with_its_fix_delivered_first),
      cmocka_unit_test(a_topic_that_wakes_nobody_waits_for_the_next_round),
      cmocka_unit_test(a_scan_reaches_its_agent_with_no_return_intact),
      cmocka_unit_test(sensor_targets_are_listed_once_and_bounded),
      cmocka_unit_test(mailbox_keeps_the_newest_in_order),
      cmocka_unit_test(two_writers_for_one_id_are_reported_and_a_restart_is_not),
      cmocka_unit_test(a_flood_of_made_up_ids_is_bounded),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
