#pragma once
// The few numbers of a run's true connectivity that summary.json reports.
#include <limits>

#include "runner/run_log.hpp"

namespace dfcov::sim {

// λ2 of a graph with more than one component is 0; this much is left to rounding.
inline constexpr double kDisconnectedLambda2 = 1e-9;

struct ConnectivitySummary {
  double min_lambda2_true = std::numeric_limits<double>::quiet_NaN();
  double time_of_min_s = std::numeric_limits<double>::quiet_NaN();
  bool disconnected = false;  // λ2 < kDisconnectedLambda2 at some logged step
  double final_lambda2_true = std::numeric_limits<double>::quiet_NaN();
};

// Over the logged steps with a λ2 (two or more live agents); NaN where there are none.
ConnectivitySummary summarise_connectivity(const RunLog& log);

}  // namespace dfcov::sim
