// What a robot repeats, and when: neither its WaypointClaim nor its AgentStatus goes out every
// tick, so the team's links do not carry a reliable sample per robot and period that says
// nothing new.
// - The claim goes out when it changes, and four times per claim_timeout_s
//   (AgentLoop::publish_claim_if_due): a neighbour keeps a claim for claim_timeout_s, so it never
//   forgets one that still holds.
// - The status goes out when anything in it but its stamp and ξ_i changes, in the tick of the
//   change, and at least every kStatusRepeat_s (status_news.hpp), inside its deadline.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <thread>

#include "dds_test_support.hpp"
#include "dfcov/agent/agent_loop.hpp"
#include "dfcov/agent/fault_bits.hpp"
#include "dfcov/agent/status_news.hpp"
#include "loop_test_rig.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::agent::AgentLoop;
using dfcov::agent::AgentSettings;
using dfcov::agent::ClockKind;
using dfcov::agent::kFaultEStop;
using dfcov::agent::kStatusRepeat_s;
using dfcov::dds::DdsLink;
using dfcov::dds::LinkConfig;
using dfcov::dds::Topic;
using dfcov::dds::topic_mask;

constexpr int kTicks = 400;  // 20 s of the agent's clock

// Agent 1 on a timer (ticked by hand) and a peer (agent 2) that sent it mission `task_kind`.
struct Rig {
  AgentSettings settings;
  std::unique_ptr<AgentLoop> loop = std::make_unique<AgentLoop>();
  std::unique_ptr<DdsLink> peer = std::make_unique<DdsLink>();

  Rig(std::uint8_t task_kind, dfcov::dds::TopicMask peer_publishes, dfcov::dds::TopicMask peer_subscribes) {
    const std::uint32_t domain = dfcov::test::private_domain_id();
    settings = dfcov::test::rig_settings(domain, ClockKind::monotonic, 0);
    assert_int_equal(static_cast<int>(loop->setup(settings)), 0);
    LinkConfig config;
    config.agent_id = 2;
    config.domain_id = domain;
    config.publishes = peer_publishes | topic_mask(Topic::mission);
    config.subscribes = peer_subscribes;
    assert_int_equal(static_cast<int>(peer->start(config)), 0);
    assert_int_equal(static_cast<int>(peer->publish(dfcov::test::mission_msg(1, task_kind))), 0);
  }
  ~Rig() {
    loop->shutdown();
    peer->stop();
  }
};

void claims_go_out_on_change_and_before_they_expire(void** /*state*/) {
  Rig rig(3, 0, topic_mask(Topic::waypoint_claim));  // effective coverage
  const AgentSettings& settings = rig.settings;
  AgentLoop* loop = rig.loop.get();
  DdsLink* peer = rig.peer.get();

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
}

// 400 ticks of a robot running a mission; an operator's e-stop is published right after a
// status went out, so a status sent only on its repeat would arrive kStatusRepeat_s later.
void status_goes_out_on_news_and_before_its_deadline(void** /*state*/) {
  Rig rig(0, topic_mask(Topic::estop), topic_mask(Topic::agent_status));  // uniform deployment
  const AgentSettings& settings = rig.settings;
  AgentLoop* loop = rig.loop.get();
  DdsLink* peer = rig.peer.get();

  double now_s = 100.0;
  int statuses = 0;
  double last_stamp_s = -1.0;
  double widest_gap_s = 0.0;
  double estop_sent_s = -1.0;  // the stamp of the status after which the e-stop was published
  double estop_told_s = -1.0;  // the stamp of the first status with the e-stop bit
  auto drain = [&] {
    dfcov_msg_AgentStatus s{};
    while (peer->take(s)) {
      if (s.agent_id != 1) continue;
      ++statuses;
      if (last_stamp_s >= 0.0 && s.time_s - last_stamp_s > widest_gap_s) widest_gap_s = s.time_s - last_stamp_s;
      last_stamp_s = s.time_s;
      if ((s.faults & kFaultEStop) != 0 && estop_told_s < 0.0) estop_told_s = s.time_s;
    }
  };
  for (int i = 0; i < kTicks; ++i) {
    const int heard_before = statuses;
    loop->tick_monotonic(now_s, 0);
    now_s += settings.period_s;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    drain();
    // Once a status of the tick just done has been heard, the next repeat is a full
    // kStatusRepeat_s away: the e-stop goes out then.
    if (estop_sent_s < 0.0 && i >= kTicks / 2 && statuses > heard_before) {
      dfcov_msg_EStop e{};
      e.target_id = 1;
      e.engaged = true;
      assert_int_equal(static_cast<int>(peer->publish(e)), 0);
      estop_sent_s = last_stamp_s;
      // Delivered before the next tick, however slow the machine (the ticks' clock is ours).
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  drain();
  std::printf("%d statuses in %d ticks, widest gap %.3f s (repeat %.3f s); e-stop published after %.3f, told at %.3f\n",
              statuses, kTicks, widest_gap_s, kStatusRepeat_s, estop_sent_s, estop_told_s);
  assert_true(loop->has_mission());
  // Repeats alone: one per kStatusRepeat_s over 20 s, plus the changes. Every tick: 400.
  assert_true(statuses >= static_cast<int>(0.5 * kTicks * settings.period_s / kStatusRepeat_s));
  assert_true(statuses <= kTicks / 3);
  assert_true(widest_gap_s <= kStatusRepeat_s + settings.period_s + 1e-6);
  // The e-stop is in the inbox at the next tick; its status goes out then or one tick later.
  assert_true(estop_sent_s >= 0.0 && estop_told_s >= 0.0);
  assert_true(estop_told_s - estop_sent_s <= 2.0 * settings.period_s + 1e-6);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(claims_go_out_on_change_and_before_they_expire),
      cmocka_unit_test(status_goes_out_on_news_and_before_its_deadline),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
