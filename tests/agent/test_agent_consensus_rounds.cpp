// The agent loop's consensus rounds of the λ2 estimator (docs/agent.md, "Connectivity"), driven
// on this test's thread while a fake simulator on a second thread plays the world and a second
// agent (id 2) with a real ctrl::Lambda2Estimator, over DDS on the loopback configuration.
//  - lockstep: every step is SimClock{k, round 0} (the tick, round 0) and then rounds 1 .. R−1,
//    each announced only once the agent's previous state is in (docs/processes.md); the agent
//    runs exactly R rounds per tick, stamps them t_k + r·T/R, holds back the peer's
//    same-round state (the peer publishes it before the clock, on purpose), ignores a round
//    number ≥ R, and both estimates reach the true λ2 = 2·a12 of the static pair;
//  - the same run twice gives the agent's states bit for bit (the rounds are synchronous
//    whatever the threads do);
//  - monotonic: with R rounds per period, every R-th timer call is a control tick and every
//    call a round.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "agent_test_support.hpp"
#include "dds_test_support.hpp"
#include "dfcov/agent/agent_loop.hpp"
#include "dfcov/agent/consensus_rounds.hpp"
#include "dfcov/controller/connect/link_weight.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Status;
using dfcov::agent::AgentLoop;
using dfcov::agent::AgentSettings;
using dfcov::dds::DdsLink;
using dfcov::dds::LinkConfig;
using dfcov::dds::Topic;
using dfcov::dds::topic_mask;
namespace ctrl = dfcov::ctrl;

constexpr double kPeriod_s = 0.05;
constexpr std::int32_t kRounds = 4;
constexpr std::uint64_t kSteps = 200;  // 10 s: the pair's estimate settles in ~3 s (default gains)
constexpr double kPeerX_m = 8.0;
constexpr double kPeerY_m = 8.0;
// Both estimates after 10 s against 2·a12; the estimator converges to ~1e-6 here.
constexpr double kLambda2Tolerance = 1e-3;

ctrl::ConnectivityParams connectivity_params() {
  ctrl::ConnectivityParams p;
  p.enabled = true;
  p.team_size = 2;
  p.rounds_per_period = kRounds;
  p.barrier_gain = 0.0;  // estimate only: the pair stays where it is
  return p;
}

AgentSettings settings_for(std::uint32_t domain, bool monotonic) {
  AgentSettings s;
  s.agent_id = 1;
  s.domain_id = domain;
  s.clock = monotonic ? dfcov::agent::ClockKind::monotonic : dfcov::agent::ClockKind::lockstep;
  s.period_s = kPeriod_s;
  s.robot.id = 1;
  s.robot.period_s = kPeriod_s;
  s.robot.dynamics = ctrl::DynamicsKind::unicycle;
  s.robot.radii.safety_m = 0.5;
  s.robot.radii.detection_m = 2.0;
  s.robot.connectivity = connectivity_params();
  s.start = dfcov::Pose{2.0, 2.5, 0.0};
  return s;
}

// No coverage gain: the agent holds still, so the pair's λ2 is known exactly.
dfcov_msg_Mission still_mission() {
  dfcov_msg_Mission m = dfcov::test::mission_msg(1, 0);
  m.gain_coverage = 0.0;
  return m;
}

std::unique_ptr<DdsLink> world_link(std::uint32_t domain) {
  auto link = std::make_unique<DdsLink>();
  LinkConfig c;
  c.agent_id = 2;
  c.domain_id = domain;
  c.publishes = topic_mask(Topic::agent_pose, Topic::agent_descriptor, Topic::mission, Topic::sim_clock,
                           Topic::connectivity_state);
  c.subscribes = topic_mask(Topic::step_done, Topic::connectivity_state);
  c.wake_on = topic_mask(Topic::step_done, Topic::connectivity_state);
  assert_int_equal(static_cast<int>(link->start(c)), static_cast<int>(Status::ok));
  assert_int_equal(static_cast<int>(link->publish(still_mission())), 0);
  assert_int_equal(static_cast<int>(link->publish(dfcov::test::peer_descriptor(2))), 0);
  return link;
}

// What the fake world saw and did.
struct Played {
  std::vector<dfcov_msg_ConnectivityState> agent_states;  // agent 1's, in arrival order
  double peer_lambda2 = 0.0;
  std::uint64_t steps = 0;
  bool stuck = false;
};

// What the agent's side watches while the world plays (Played is read only after the join).
struct PlayProgress {
  std::atomic<std::uint64_t> steps{0};
  std::atomic<bool> stuck{false};
  std::atomic<std::uint64_t> clocks_ignored{0};  // the agent's count, copied by the thread that serves it
};

// The peer: one estimator round with agent 1's newest state, then its own state out.
class Peer {
 public:
  Peer() {
    (void)estimator_.configure(connectivity_params(), 2);
  }
  void round(double time_s, const dfcov_msg_ConnectivityState* agent_state, DdsLink& link) {
    if (agent_state != nullptr) (void)estimator_.receive(dfcov::agent::from_msg(*agent_state));
    (void)estimator_.round(time_s, dfcov::Vec2(kPeerX_m, kPeerY_m), kPeriod_s / kRounds);
    (void)link.publish(dfcov::agent::to_msg(estimator_.message(time_s, dfcov::Vec2(kPeerX_m, kPeerY_m))));
  }
  double lambda2() const { return estimator_.lambda2(); }

 private:
  ctrl::Lambda2Estimator estimator_{};
};

// Waits (bounded) until `done` holds, taking what arrives.
template <typename Done>
bool wait_taking(DdsLink& link, Played& played, std::uint64_t& last_done, Done done) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!done()) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    const std::uint64_t seen = link.arrivals();
    dfcov_msg_StepDone d{};
    while (link.take(d)) last_done = d.step > last_done ? d.step : last_done;
    dfcov_msg_ConnectivityState s{};
    while (link.take(s)) played.agent_states.push_back(s);
    if (!done()) (void)link.wait_arrival(seen, 20'000'000);
  }
  return true;
}

bool has_state_at(const Played& played, double time_s) {
  return !played.agent_states.empty() && played.agent_states.back().time_s == time_s;
}

void play_lockstep(DdsLink& link, Played& played, PlayProgress& progress, std::atomic<bool>& stop) {
  Peer peer;
  std::uint64_t last_done = 0;
  bool ready = false;
  while (!ready && !stop.load()) {
    dfcov_msg_StepDone d{};
    while (link.take(d)) ready = ready || d.step == 0;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  dfcov_msg_ConnectivityState newest{};  // the agent's last state of the previous step
  bool has_newest = false;
  for (std::uint64_t k = 1; k <= kSteps && !stop.load(); ++k) {
    const double t_s = static_cast<double>(k) * kPeriod_s;
    dfcov_msg_AgentPose pose{};
    pose.agent_id = 2;
    pose.time_s = t_s;
    pose.x_m = kPeerX_m;
    pose.y_m = kPeerY_m;
    (void)link.publish(pose);
    // The peer's round 0 goes out before the agent ticks: the agent must hold it back.
    peer.round(t_s, has_newest ? &newest : nullptr, link);
    (void)link.publish(dfcov_msg_SimClock{0, k, t_s, kPeriod_s, 0, 0});
    if (!wait_taking(link, played, last_done, [&] { return last_done >= k && has_state_at(played, t_s); })) {
      played.stuck = true;
      progress.stuck.store(true);
      return;
    }
    for (std::int32_t r = 1; r < kRounds; ++r) {
      const double round_s = dfcov::agent::consensus_round_time_s(t_s, kPeriod_s, kRounds, r);
      const dfcov_msg_ConnectivityState previous = played.agent_states.back();
      peer.round(round_s, &previous, link);
      (void)link.publish(dfcov_msg_SimClock{0, k, t_s, kPeriod_s, static_cast<std::uint8_t>(r), 0});
      if (!wait_taking(link, played, last_done, [&] { return has_state_at(played, round_s); })) {
        played.stuck = true;
        progress.stuck.store(true);
        return;
      }
    }
    // A round the period does not have: ignored, no state comes back for it. The agent must
    // have taken it before the next step's clock, which would replace it in its one-deep
    // history (a load that delays the agent did so).
    if (k == kSteps / 2) {
      (void)link.publish(dfcov_msg_SimClock{0, k, t_s, kPeriod_s, kRounds, 0});
      (void)dfcov::test::wait_until([&] { return progress.clocks_ignored.load() >= 1; }, [] {}, 0.001);
    }
    newest = played.agent_states.back();
    has_newest = true;
    played.steps = k;
    progress.steps.store(k);
  }
  played.peer_lambda2 = peer.lambda2();
}

struct LockstepRun {
  Played played;
  dfcov::agent::LoopCounters counters;
  dfcov::agent::VerdictCounters verdicts;
  double lambda2 = 0.0;
  dfcov::Pose pose{};
};

LockstepRun run_lockstep() {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  auto loop = std::make_unique<AgentLoop>();
  assert_int_equal(static_cast<int>(loop->setup(settings_for(domain, false))), static_cast<int>(Status::ok));
  auto link = world_link(domain);
  LockstepRun run;
  std::atomic<bool> stop{false};
  PlayProgress progress;
  std::thread world([&] { play_lockstep(*link, run.played, progress, stop); });
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (loop->counters().last_step < kSteps && !progress.stuck.load() && std::chrono::steady_clock::now() < give_up) {
    (void)loop->serve_lockstep();
    progress.clocks_ignored.store(loop->counters().clock_ignored);
  }
  // The last rounds of the last step.
  const auto settle = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (progress.steps.load() < kSteps && !progress.stuck.load() && std::chrono::steady_clock::now() < settle) {
    (void)loop->serve_lockstep();
    progress.clocks_ignored.store(loop->counters().clock_ignored);
  }
  stop.store(true);
  world.join();
  run.counters = loop->counters();
  run.verdicts = loop->verdicts();
  run.lambda2 = loop->lambda2_estimate();
  run.pose = loop->pose();
  loop->shutdown();
  link->stop();
  return run;
}

void lockstep_rounds_reach_the_pair_lambda2(void** /*state*/) {
  const LockstepRun run = run_lockstep();
  const dfcov::agent::LoopCounters& c = run.counters;
  const double distance_m = std::hypot(run.pose.x_m - kPeerX_m, run.pose.y_m - kPeerY_m);
  const double truth = 2.0 * ctrl::link_weight(connectivity_params(), distance_m).value;
  std::printf("steps %llu, ticks %llu, rounds %llu, held %llu, dropped %llu, round errors %llu, clocks ignored %llu\n",
              static_cast<unsigned long long>(run.played.steps), static_cast<unsigned long long>(c.ticks),
              static_cast<unsigned long long>(c.consensus_rounds), static_cast<unsigned long long>(c.consensus_states_held),
              static_cast<unsigned long long>(c.consensus_states_dropped),
              static_cast<unsigned long long>(c.consensus_round_errors), static_cast<unsigned long long>(c.clock_ignored));
  std::printf("distance %.4f m: true lambda2 %.6f, agent %.6f, peer %.6f\n", distance_m, truth, run.lambda2,
              run.played.peer_lambda2);
  assert_false(run.played.stuck);
  assert_int_equal(run.played.steps, kSteps);
  assert_int_equal(c.ticks, kSteps);
  assert_int_equal(c.consensus_rounds, kSteps * kRounds);  // R per period, not more, not fewer
  assert_int_equal(c.consensus_round_errors, 0);
  assert_true(c.clock_ignored >= 1);  // the round number the period does not have
  // Every round's state came back, stamped t_k + r·T/R, in order.
  assert_int_equal(run.played.agent_states.size(), kSteps * kRounds);
  for (std::size_t i = 0; i < run.played.agent_states.size(); ++i) {
    const std::uint64_t k = 1 + i / kRounds;
    const auto r = static_cast<std::int32_t>(i % kRounds);
    const double expected = dfcov::agent::consensus_round_time_s(static_cast<double>(k) * kPeriod_s, kPeriod_s, kRounds, r);
    assert_true(run.played.agent_states[i].time_s == expected);
    assert_int_equal(run.played.agent_states[i].source_id, 1);
  }
  // The peer's round-0 state is published before each tick's clock: each one was held back.
  assert_true(c.consensus_states_held >= kSteps - 1);
  assert_int_equal(c.consensus_states_dropped, 0);
  // The peer's states and the clocks share one writer here, so none can come after its round.
  assert_int_equal(c.consensus_states_late, 0);
  assert_int_equal(run.verdicts.rejected(), 0);
  // Still: no coverage gain, no barrier.
  assert_true(std::fabs(run.pose.x_m - 2.0) < 1e-9 && std::fabs(run.pose.y_m - 2.5) < 1e-9);
  assert_true(std::fabs(run.lambda2 - truth) < kLambda2Tolerance);
  assert_true(std::fabs(run.played.peer_lambda2 - truth) < kLambda2Tolerance);
}

void lockstep_rounds_repeat_bit_for_bit(void** /*state*/) {
  const LockstepRun a = run_lockstep();
  const LockstepRun b = run_lockstep();
  assert_false(a.played.stuck || b.played.stuck);
  assert_int_equal(a.played.agent_states.size(), b.played.agent_states.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.played.agent_states.size(); ++i) {
    const dfcov_msg_ConnectivityState& x = a.played.agent_states[i];
    const dfcov_msg_ConnectivityState& y = b.played.agent_states[i];
    const bool same = x.time_s == y.time_s && x.state.x == y.state.x && x.state.z_mean == y.state.z_mean &&
                      x.state.w_mean == y.state.w_mean && x.state.z_square == y.state.z_square &&
                      x.state.w_square == y.state.w_square;
    differing += same ? 0 : 1;
  }
  std::printf("%zu of %zu states differ between the two runs\n", differing, a.played.agent_states.size());
  assert_int_equal(differing, 0);
}

void monotonic_timer_calls_are_rounds(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  auto loop = std::make_unique<AgentLoop>();
  const AgentSettings settings = settings_for(domain, true);
  assert_true(std::fabs(dfcov::agent::monotonic_timer_period_s(settings) - kPeriod_s / kRounds) < 1e-15);
  assert_int_equal(static_cast<int>(loop->setup(settings)), static_cast<int>(Status::ok));
  auto link = world_link(domain);
  // Before the mission arrives the calls still tick (stopped), but run no round.
  double now_s = 100.0;
  std::uint64_t calls = 0;
  assert_true(dfcov::test::wait_until([&] { return loop->has_mission(); }, [&] {
    loop->tick_monotonic(now_s, 0);
    now_s += kPeriod_s / kRounds;
    ++calls;
  }));
  const std::uint64_t ticks_before = loop->counters().ticks;
  const std::uint64_t rounds_before = loop->counters().consensus_rounds;
  // Start on a period boundary, as the timer does after a tick.
  while (calls % kRounds != 0) {
    loop->tick_monotonic(now_s, 0);
    now_s += kPeriod_s / kRounds;
    ++calls;
  }
  const std::uint64_t ticks_aligned = loop->counters().ticks;
  const std::uint64_t rounds_aligned = loop->counters().consensus_rounds;
  constexpr std::uint64_t kPeriods = 25;
  for (std::uint64_t i = 0; i < kPeriods * kRounds; ++i) {
    loop->tick_monotonic(now_s, 0);
    now_s += kPeriod_s / kRounds;
    // Real time for the link to send each state: its outbox keeps only the newest.
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const dfcov::agent::LoopCounters& c = loop->counters();
  std::printf("monotonic: ticks %llu -> %llu, rounds %llu -> %llu\n", static_cast<unsigned long long>(ticks_before),
              static_cast<unsigned long long>(c.ticks), static_cast<unsigned long long>(rounds_before),
              static_cast<unsigned long long>(c.consensus_rounds));
  assert_int_equal(c.ticks - ticks_aligned, kPeriods);
  assert_int_equal(c.consensus_rounds - rounds_aligned, kPeriods * kRounds);
  assert_int_equal(c.consensus_round_errors, 0);
  assert_true(std::isfinite(loop->lambda2_estimate()));
  // The states left at the timer's pace: stamps T/R apart (a multiple of it where one was
  // overwritten in the outbox before it was sent), and most of them sent.
  std::vector<dfcov_msg_ConnectivityState> states;
  (void)dfcov::test::wait_until([&] { return states.size() >= kPeriods * kRounds / 2; }, [&] {
    dfcov_msg_ConnectivityState s{};
    while (link->take(s)) states.push_back(s);
  });
  std::size_t one_round_apart = 0;
  for (std::size_t i = 1; i < states.size(); ++i) {
    const double rounds_apart = (states[i].time_s - states[i - 1].time_s) / (kPeriod_s / kRounds);
    assert_true(rounds_apart > 0.5);
    assert_true(std::fabs(rounds_apart - std::round(rounds_apart)) < 1e-6);
    one_round_apart += std::fabs(rounds_apart - 1.0) < 1e-6 ? 1 : 0;
  }
  std::printf("monotonic: %zu states heard, %zu one round apart\n", states.size(), one_round_apart);
  assert_true(one_round_apart >= states.size() / 2);
  loop->shutdown();
  link->stop();
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(lockstep_rounds_reach_the_pair_lambda2),
      cmocka_unit_test(lockstep_rounds_repeat_bit_for_bit),
      cmocka_unit_test(monotonic_timer_calls_are_rounds),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
