// A robot's WaypointClaim goes out when it changes and is repeated four times per
// claim_timeout_s (AgentLoop::publish_claim_if_due), not every tick: a neighbour keeps a claim
// for claim_timeout_s, so it never forgets one that still holds, and the team's links do not
// carry a reliable sample per robot and period that says nothing new.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <thread>

#include "dds_test_support.hpp"
#include "dfcov/agent/agent_loop.hpp"
#include "loop_test_rig.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::agent::AgentLoop;
using dfcov::agent::AgentSettings;
using dfcov::agent::ClockKind;
using dfcov::dds::DdsLink;
using dfcov::dds::LinkConfig;
using dfcov::dds::Topic;
using dfcov::dds::topic_mask;

constexpr int kTicks = 400;  // 20 s of the agent's clock

void claims_go_out_on_change_and_before_they_expire(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  AgentSettings settings = dfcov::test::rig_settings(domain, ClockKind::monotonic, 0);
  auto loop = std::make_unique<AgentLoop>();
  assert_int_equal(static_cast<int>(loop->setup(settings)), 0);
  auto peer = std::make_unique<DdsLink>();
  LinkConfig config;
  config.agent_id = 2;
  config.domain_id = domain;
  config.publishes = topic_mask(Topic::mission);
  config.subscribes = topic_mask(Topic::waypoint_claim);
  assert_int_equal(static_cast<int>(peer->start(config)), 0);
  assert_int_equal(static_cast<int>(peer->publish(dfcov::test::mission_msg(1, 3))), 0);  // effective coverage

  const double repeat_s = 0.25 * settings.robot.switching.claim_timeout_s;
  double now_s = 100.0;
  int claims = 0;
  double last_stamp_s = -1.0;
  double widest_gap_s = 0.0;
  bool any_active = false;
  auto drain = [&] {
    dfcov_msg_WaypointClaim c{};
    while (peer->take(c)) {
      if (c.source_id != 1) continue;
      ++claims;
      any_active = any_active || c.active;
      if (last_stamp_s >= 0.0 && c.time_s - last_stamp_s > widest_gap_s) widest_gap_s = c.time_s - last_stamp_s;
      last_stamp_s = c.time_s;
    }
  };
  for (int i = 0; i < kTicks; ++i) {
    loop->tick_monotonic(now_s, 0);
    now_s += settings.period_s;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    drain();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  drain();
  std::printf("%d claims in %d ticks, widest gap %.3f s (repeat %.3f s), active: %d\n", claims, kTicks, widest_gap_s,
              repeat_s, any_active ? 1 : 0);
  assert_true(loop->has_mission());
  // Repeats alone: one per repeat_s over the 20 s once the mission is in. Every tick: 400.
  assert_true(claims >= static_cast<int>(0.5 * kTicks * settings.period_s / repeat_s));
  assert_true(claims <= kTicks / 8);
  assert_true(widest_gap_s <= repeat_s + settings.period_s + 1e-6);
  loop->shutdown();
  peer->stop();
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(claims_go_out_on_change_and_before_they_expire),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
