#include "dfcov/controller/adf/polynomial.hpp"

namespace dfcov::ctrl {

double polynomial_value(const AdfParams& params, const Pose& pose, const Vec2& q) {
  const Vec2 delta = q - pose.position();
  const double rho2 = params.radius_m * params.radius_m;
  const double dist2 = delta.squaredNorm();
  if (dist2 >= rho2) return 0.0;
  const double gap = dist2 - rho2;
  return params.amplitude * gap * gap / (rho2 * rho2);
}

AdfSample polynomial_sample(const AdfParams& params, const Pose& pose, const Vec2& q) {
  const Vec2 delta = q - pose.position();
  const double rho2 = params.radius_m * params.radius_m;
  const double dist2 = delta.squaredNorm();
  AdfSample s;
  if (dist2 >= rho2) return s;
  const double gap = dist2 - rho2;
  s.value = params.amplitude * gap * gap / (rho2 * rho2);
  // ∂‖Δ‖²/∂(x, y) = −2Δ, so ∂d/∂(x, y) = −4A(‖Δ‖² − ρ²)Δ/ρ⁴; θ plays no part.
  const double factor = -4.0 * params.amplitude * gap / (rho2 * rho2);
  s.gradient.x() = factor * delta.x();
  s.gradient.y() = factor * delta.y();
  return s;
}

}  // namespace dfcov::ctrl
