#pragma once
// The consensus rounds of the λ2 estimators in the in-process mode (docs/scenario-format.md,
// [connectivity]). Per control step at t: rounds_per_period rounds, round k at t + k·T/R, all
// before the ticks of that step so that each tick uses the freshest estimate. One round: hand
// every live agent the connectivity messages due at this round, let it run its round, and
// broadcast its new state over the simulated radio (range and loss apply), due RoundTiming
// rounds later.
#include <cstdint>
#include <vector>

#include "dfcov/controller/agent_controller.hpp"
#include "runner/message_bus.hpp"
#include "scenario/round_timing.hpp"
#include "scenario/scenario.hpp"

namespace dfcov::sim {

struct RoundAgent {
  ctrl::AgentController* controller = nullptr;
  Pose pose{};  // held through the step's rounds: the in-process plant moves once per period
  bool alive = true;  // a dead agent neither sends nor runs rounds
};

class ConnectivityRounds {
 public:
  explicit ConnectivityRounds(const Scenario& scenario);

  bool enabled() const { return enabled_; }
  // The step's rounds. `agents` in scenario order; a failed round counts as a controller error.
  void run(std::int64_t step, const std::vector<RoundAgent>& agents, MessageBus& bus,
           std::vector<std::int64_t>& controller_errors);

 private:
  bool enabled_ = false;
  std::int32_t rounds_per_period_ = 1;
  RoundTiming timing_{};
  std::vector<Vec2> positions_;
  std::vector<bool> alive_;
};

}  // namespace dfcov::sim
