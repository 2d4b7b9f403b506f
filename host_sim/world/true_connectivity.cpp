#include "world/true_connectivity.hpp"

#include <algorithm>

#include <Eigen/Eigenvalues>

#include "dfcov/controller/connect/link_weight.hpp"

namespace dfcov::sim {

ConnectivityTruth true_connectivity(const ctrl::ConnectivityParams& params, const std::vector<Vec2>& positions) {
  ConnectivityTruth truth;
  const auto n = static_cast<Eigen::Index>(positions.size());
  if (n < 2) return truth;
  Eigen::MatrixXd laplacian = Eigen::MatrixXd::Zero(n, n);
  truth.min_distance_m = std::numeric_limits<double>::infinity();
  truth.max_distance_m = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const Vec2 between = positions[static_cast<std::size_t>(i)] - positions[static_cast<std::size_t>(j)];
      const double distance_m = between.norm();
      truth.min_distance_m = std::min(truth.min_distance_m, distance_m);
      truth.max_distance_m = std::max(truth.max_distance_m, distance_m);
      const double a = ctrl::link_weight(params, distance_m).value;
      laplacian(i, j) = laplacian(j, i) = -a;
      laplacian(i, i) += a;
      laplacian(j, j) += a;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(laplacian, Eigen::EigenvaluesOnly);
  // L is positive semi-definite; a disconnected graph's λ2 = 0 may come out as −1e-17.
  truth.lambda2 = std::max(0.0, solver.eigenvalues()(1));
  return truth;
}

std::optional<ctrl::ConnectivityParams> truth_connectivity_params(const Scenario& scenario) {
  if (scenario.agents.size() < 2) return std::nullopt;
  if (scenario.connectivity) return scenario.connectivity;
  if (!(scenario.comms.range_m > 0.0)) return std::nullopt;
  ctrl::ConnectivityParams params;
  params.range_m = scenario.comms.range_m;
  params.team_size = static_cast<std::uint16_t>(std::min<std::size_t>(scenario.agents.size(), 65535));
  return params;
}

}  // namespace dfcov::sim
