#include "dfcov/controller/connect/connectivity_term.hpp"

#include <algorithm>
#include <cmath>

namespace dfcov::ctrl {

double connectivity_barrier_slope(const ConnectivityParams& params, double lambda2_estimate) {
  const double gap = std::isfinite(lambda2_estimate)
                         ? std::max(params.barrier_floor, lambda2_estimate - params.barrier_epsilon)
                         : params.barrier_floor;
  const double s = std::sinh(gap);
  return -1.0 / (s * s);
}

Vec2 connectivity_gradient(const ConnectivityParams& params, double lambda2_estimate, const Vec2& lambda2_gradient) {
  if (!is_finite(lambda2_gradient)) return Vec2::Zero();
  return params.barrier_gain * connectivity_barrier_slope(params, lambda2_estimate) * lambda2_gradient;
}

}  // namespace dfcov::ctrl
