#pragma once
// What the world hears of the agents' λ2 estimators over DDS (docs/processes.md,
// "Connectivity"): each agent's newest ConnectivityState, the λ̂2 it stands for, and whether
// the agent has sent its state of a given consensus round (the world's round barrier).
#include <cstdint>
#include <limits>
#include <map>

#include "dfcov.h"
#include "dfcov/controller/connect/connectivity_params.hpp"
#include "dfcov/controller/connect/lambda2_estimator.hpp"

namespace dfcov::sim {

class ConnectivityWatch {
 public:
  void add_agent(std::uint16_t id, const ctrl::ConnectivityParams& params);

  // The newest state per agent; states of unknown ids, non-finite or older ones are not kept.
  void take(const dfcov_msg_ConnectivityState& state);

  // Its state stamped round_time_s (or later) has arrived.
  bool has_round(std::uint16_t id, double round_time_s) const;
  void count_missed_round(std::uint16_t id);

  // (k3/k2)(1 − z_square) of its newest state with its own gains, as
  // ctrl::Lambda2Estimator::lambda2() computes it; NaN when none was heard.
  double lambda2_estimate(std::uint16_t id) const;
  std::uint64_t states(std::uint16_t id) const;
  std::uint64_t missed_rounds(std::uint16_t id) const;

 private:
  struct Heard {
    ctrl::ConnectivityParams params{};
    bool has_state = false;
    double time_s = 0.0;
    double z_square = 0.0;
    std::uint64_t states = 0;
    std::uint64_t missed_rounds = 0;
  };
  const Heard* find(std::uint16_t id) const;

  std::map<std::uint16_t, Heard> agents_;
};

}  // namespace dfcov::sim
