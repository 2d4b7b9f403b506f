#include "report/connectivity_summary.hpp"

#include <cmath>

namespace dfcov::sim {

ConnectivitySummary summarise_connectivity(const RunLog& log) {
  ConnectivitySummary out;
  for (const ConnectivityRow& row : log.connectivity) {
    const double lambda2 = row.truth.lambda2;
    if (std::isnan(lambda2)) continue;
    // The first minimum: when the graph was first at its weakest.
    if (std::isnan(out.min_lambda2_true) || lambda2 < out.min_lambda2_true) {
      out.min_lambda2_true = lambda2;
      out.time_of_min_s = row.t_s;
    }
    out.disconnected = out.disconnected || lambda2 < kDisconnectedLambda2;
  }
  if (!log.connectivity.empty()) out.final_lambda2_true = log.connectivity.back().truth.lambda2;
  return out;
}

}  // namespace dfcov::sim
