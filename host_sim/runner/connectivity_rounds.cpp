#include "runner/connectivity_rounds.hpp"

namespace dfcov::sim {

ConnectivityRounds::ConnectivityRounds(const Scenario& scenario)
    : enabled_(scenario.connectivity && scenario.connectivity->enabled) {
  if (!enabled_) return;
  rounds_per_period_ = scenario.connectivity->rounds_per_period;
  timing_ = round_timing(scenario.period_s, rounds_per_period_, scenario.comms.delay_s);
}

void ConnectivityRounds::run(std::int64_t step, const std::vector<RoundAgent>& agents, MessageBus& bus,
                             std::vector<std::int64_t>& controller_errors) {
  if (!enabled_) return;
  positions_.resize(agents.size());
  alive_.resize(agents.size());
  for (std::size_t i = 0; i < agents.size(); ++i) {
    positions_[i] = agents[i].pose.position();
    alive_[i] = agents[i].alive;
  }
  for (std::int32_t k = 0; k < rounds_per_period_; ++k) {
    // Times from the global round index: every round lies on one grid, whatever the step.
    const std::int64_t round = step * rounds_per_period_ + k;
    const double t_s = static_cast<double>(round) * timing_.round_s;
    bus.deliver_round_due(round, [&](std::size_t receiver, const Message& m) {
      if (agents[receiver].alive) (void)agents[receiver].controller->receive_connectivity(m.connectivity);
    });
    for (std::size_t i = 0; i < agents.size(); ++i) {
      if (!agents[i].alive) continue;
      if (!is_ok(agents[i].controller->connectivity_round(t_s, agents[i].pose))) ++controller_errors[i];
    }
    Message m;
    m.kind = Message::Kind::connectivity;
    for (std::size_t i = 0; i < agents.size(); ++i) {
      if (!agents[i].alive) continue;
      m.connectivity = agents[i].controller->connectivity_message();
      bus.broadcast_round(m, i, round + timing_.delivery_rounds, positions_, alive_);
    }
  }
}

}  // namespace dfcov::sim
