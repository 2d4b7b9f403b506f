#pragma once
// Where a control period's consensus rounds fall (docs/processes.md, "Connectivity rounds"):
// with R = rounds_per_period, round r of the period that starts at t_k is at t_k + r·T/R,
// r = 0 .. R − 1; round 0 is run in the tick at t_k. The agent and the simulator both compute
// the stamps with this one expression, so a round's states carry bit-equal times.
#include <cstdint>

#include "dfcov/controller/connect/connectivity_params.hpp"

namespace dfcov::agent {

// Rounds per control period: 1 without connectivity (the tick alone).
inline std::int32_t consensus_rounds(const ctrl::ConnectivityParams& params) {
  return params.enabled ? params.rounds_per_period : 1;
}

inline double consensus_round_time_s(double step_time_s, double period_s, std::int32_t rounds, std::int32_t round) {
  return step_time_s + static_cast<double>(round) * (period_s / static_cast<double>(rounds));
}

}  // namespace dfcov::agent
