#include "dfcov/controller/adf/polynomial.hpp"

namespace dfcov::ctrl {

double polynomial_value(const PreparedAdf& adf, const Vec2& q) {
  const Vec2 delta = q - adf.pose.position();
  const double rho2 = adf.params.radius_m * adf.params.radius_m;
  const double dist2 = delta.squaredNorm();
  if (dist2 >= rho2) return 0.0;
  const double gap = dist2 - rho2;
  return adf.params.amplitude * gap * gap / (rho2 * rho2);
}

AdfSample polynomial_sample(const PreparedAdf& adf, const Vec2& q) {
  const Vec2 delta = q - adf.pose.position();
  const double rho2 = adf.params.radius_m * adf.params.radius_m;
  const double dist2 = delta.squaredNorm();
  AdfSample s;
  if (dist2 >= rho2) return s;
  const double gap = dist2 - rho2;
  s.value = adf.params.amplitude * gap * gap / (rho2 * rho2);
  // ∂‖Δ‖²/∂(x, y) = −2Δ, so ∂d/∂(x, y) = −4A(‖Δ‖² − ρ²)Δ/ρ⁴; θ plays no part.
  const double factor = -4.0 * adf.params.amplitude * gap / (rho2 * rho2);
  s.gradient.x() = factor * delta.x();
  s.gradient.y() = factor * delta.y();
  return s;
}

}  // namespace dfcov::ctrl
