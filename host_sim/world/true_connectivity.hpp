#pragma once
// The true algebraic connectivity of the team's communication graph (thesis §2.5): λ2 of the
// weighted Laplacian L = D − A, with the controllers' own link weights a_ij = ctrl::link_weight
// over the true positions, so the estimates λ̂2 are compared with exactly what they estimate.
#include <limits>
#include <optional>
#include <vector>

#include "dfcov/common/geometry.hpp"
#include "dfcov/controller/connect/connectivity_params.hpp"
#include "scenario/scenario.hpp"

namespace dfcov::sim {

struct ConnectivityTruth {
  // NaN with fewer than two agents: a graph of one has no second eigenvalue.
  double lambda2 = std::numeric_limits<double>::quiet_NaN();
  double min_distance_m = std::numeric_limits<double>::quiet_NaN();
  double max_distance_m = std::numeric_limits<double>::quiet_NaN();
};

// `positions`: the agents that take part (the live ones).
ConnectivityTruth true_connectivity(const ctrl::ConnectivityParams& params, const std::vector<Vec2>& positions);

// What the truth is measured with: [connectivity] when the scenario has it, else the default
// parameters with R_com = comms.range_m when the radio's range is finite, so that a run
// without connectivity control still reports its λ2. None with fewer than two agents, or with
// neither table nor range (every agent hears every other: there is no graph to speak of).
std::optional<ctrl::ConnectivityParams> truth_connectivity_params(const Scenario& scenario);

}  // namespace dfcov::sim
