#pragma once
// An AgentLoop driven by hand in a test, and the links of the peers around it (a neighbour, the
// simulator, an operator: one DdsLink that publishes what they would). Shared by the loop tests
// over DDS (test_agent_holds, test_agent_time_base).
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "agent_test_support.hpp"
#include "dfcov/agent/agent_loop.hpp"

namespace dfcov::test {

inline constexpr double kRigPeriod_s = 0.05;
inline constexpr double kRigStartX_m = 2.0;
inline constexpr double kRigStartY_m = 2.5;

// Agent 1, a unicycle with ideal actuation at (2, 2.5), waiting for `wait_for` others.
inline agent::AgentSettings rig_settings(std::uint32_t domain, agent::ClockKind clock, std::uint16_t wait_for) {
  agent::AgentSettings s;
  s.agent_id = 1;
  s.domain_id = domain;
  s.clock = clock;
  s.period_s = kRigPeriod_s;
  s.robot.id = 1;
  s.robot.period_s = kRigPeriod_s;
  s.robot.dynamics = ctrl::DynamicsKind::unicycle;
  s.robot.radii.safety_m = 0.5;
  s.robot.radii.detection_m = 2.0;
  s.start = Pose{kRigStartX_m, kRigStartY_m, 0.0};
  s.comms.wait_for_neighbours = wait_for;
  return s;
}

// A peer's link: it publishes as agent `id` (its own partition), and as the launcher and the
// simulator would; it hears the agent's StepDone and AgentStatus.
inline std::unique_ptr<dds::DdsLink> rig_peer_link(std::uint32_t domain, std::uint16_t id) {
  auto link = std::make_unique<dds::DdsLink>();
  dds::LinkConfig config;
  config.agent_id = id;
  config.domain_id = domain;
  config.publishes = dds::topic_mask(dds::Topic::agent_descriptor, dds::Topic::mission, dds::Topic::sim_clock);
  config.subscribes = dds::topic_mask(dds::Topic::step_done, dds::Topic::agent_status);
  if (!is_ok(link->start(config))) return nullptr;
  return link;
}

inline double rig_moved_m(const agent::AgentLoop& loop) {
  return std::hypot(loop.pose().x_m - kRigStartX_m, loop.pose().y_m - kRigStartY_m);
}

// A monotonic agent ticked by hand at a clock of the test's (now_s, from 100 s), with a peer
// (agent 2) that sent it a deployment mission.
struct MonotonicAgent {
  std::unique_ptr<agent::AgentLoop> loop = std::make_unique<agent::AgentLoop>();
  std::unique_ptr<dds::DdsLink> peer2;
  double timer_period_s = 0.0;
  double now_s = 100.0;
  std::uint64_t overruns = 0;

  // Set up, mission 1 sent and applied.
  bool start(const agent::AgentSettings& settings) {
    if (!is_ok(loop->setup(settings))) return false;
    peer2 = rig_peer_link(settings.domain_id, 2);
    if (peer2 == nullptr || !is_ok(peer2->publish(mission_msg(1, 0)))) return false;
    timer_period_s = agent::monotonic_timer_period_s(settings);
    return tick_until([this] { return loop->has_mission(); });
  }
  // One control tick; `late`: the timer missed a period before it.
  void tick(bool late = false) {
    if (late) ++overruns;
    loop->tick_monotonic(now_s, overruns);
    now_s += timer_period_s;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  // Ticks until `done()` (at most 4000 ticks, about 10 s of wall time); whether it came.
  template <typename Done>
  bool tick_until(Done done) {
    for (int i = 0; i < 4000 && !done(); ++i) tick();
    return done();
  }
};

}  // namespace dfcov::test
