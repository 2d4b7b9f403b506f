// AgentLoop's consensus rounds of the λ2 estimator (docs/agent.md, "Connectivity"): each round
// hands the neighbours' states over to the controller, runs the estimator once and leaves the
// new state to be published. R rounds per control period: round 0 in the tick, rounds 1 .. R−1
// on the lockstep clock's later rounds or on the monotonic timer's calls between ticks.
#include <cmath>
#include <limits>

#include "dfcov/agent/agent_loop.hpp"
#include "dfcov/agent/consensus_rounds.hpp"

namespace dfcov::agent {

double monotonic_timer_period_s(const AgentSettings& settings) {
  return settings.period_s / static_cast<double>(consensus_rounds(settings.robot.connectivity));
}

double AgentLoop::lambda2_estimate() const {
  return connectivity_on() ? controller_.lambda2_estimate() : std::numeric_limits<double>::quiet_NaN();
}

// Without connectivity (or before a mission) the states are drained unread, so the inbox
// holds only what the next round can use.
void AgentLoop::take_connectivity(double round_time_s) {
  const bool use = connectivity_on();
  // A state stamped before the previous round was meant for that one or an earlier one.
  const double round_s = settings_.period_s / static_cast<double>(consensus_rounds(settings_.robot.connectivity));
  const auto hand_over = [&](const ctrl::ConnectivityMessage& m) {
    if (RoundHoldback::due(m.time_s, round_time_s - round_s)) ++counters_.consensus_states_late;
    return connectivity_verdict(controller_.receive_connectivity(m));
  };
  if (use) {
    ctrl::ConnectivityMessage held{};
    while (holdback_.release(round_time_s, held)) verdicts_.count(hand_over(held));
  }
  dfcov_msg_ConnectivityState m{};
  while (link_.take(m)) {
    if (!use) continue;
    Verdict v = connectivity_verdict(m, settings_.agent_id);
    if (v == Verdict::accepted) v = table_.admit(m.source_id, m.time_s, round_time_s);
    if (v == Verdict::accepted && !RoundHoldback::due(m.time_s, round_time_s)) {
      ++counters_.consensus_states_held;
      if (holdback_.hold(from_msg(m))) ++counters_.consensus_states_dropped;
      continue;  // its verdict is counted when it is handed over
    }
    if (v == Verdict::accepted) v = hand_over(from_msg(m));
    verdicts_.count(v);
  }
}

void AgentLoop::consensus_round(double round_time_s) {
  take_connectivity(round_time_s);
  ++counters_.consensus_rounds;
  // The pose of the last tick: within a period the agent knows no newer one in lockstep, and
  // in monotonic mode it is at most one period old (the link weights are smooth in it).
  if (!is_ok(controller_.connectivity_round(round_time_s, pose_))) ++counters_.consensus_round_errors;
}

void AgentLoop::lockstep_round(const dfcov_msg_SimClock& clock) {
  if (!connectivity_on()) return;
  const std::int32_t rounds = consensus_rounds(settings_.robot.connectivity);
  consensus_round(consensus_round_time_s(clock.time_s, settings_.period_s, rounds, clock.round));
  publish(to_msg(controller_.connectivity_message()));
}

}  // namespace dfcov::agent
