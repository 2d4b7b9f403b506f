#include "dfcov/controller/adf/gaussian.hpp"

#include <cmath>

namespace dfcov::ctrl {

namespace {
// Offsets of q in the agent's frame: a along the heading, b across it (Rθ Δ).
struct BodyOffset {
  double a, b;
};
BodyOffset body_offset(const PreparedAdf& adf, const Vec2& q) {
  const double dx = q.x() - adf.pose.x_m;
  const double dy = q.y() - adf.pose.y_m;
  return BodyOffset{adf.cos_theta * dx + adf.sin_theta * dy, -adf.sin_theta * dx + adf.cos_theta * dy};
}
}  // namespace

double gaussian_value(const PreparedAdf& adf, const Vec2& q) {
  const BodyOffset o = body_offset(adf, q);
  return adf.params.amplitude *
         std::exp(-0.5 * (o.a * o.a * adf.inv_sigma_x2 + o.b * o.b * adf.inv_sigma_y2));
}

AdfSample gaussian_sample(const PreparedAdf& adf, const Vec2& q) {
  const BodyOffset o = body_offset(adf, q);
  AdfSample s;
  s.value = adf.params.amplitude *
            std::exp(-0.5 * (o.a * o.a * adf.inv_sigma_x2 + o.b * o.b * adf.inv_sigma_y2));
  // With a = c·Δx + s·Δy, b = −s·Δx + c·Δy and Δ = q − Sp:
  //   ∂a/∂x = −c, ∂b/∂x = s, ∂a/∂y = −s, ∂b/∂y = −c, ∂a/∂θ = b, ∂b/∂θ = −a.
  const double wa = o.a * adf.inv_sigma_x2;
  const double wb = o.b * adf.inv_sigma_y2;
  s.gradient.x() = s.value * (wa * adf.cos_theta - wb * adf.sin_theta);
  s.gradient.y() = s.value * (wa * adf.sin_theta + wb * adf.cos_theta);
  s.gradient.z() = s.value * o.a * o.b * (adf.inv_sigma_y2 - adf.inv_sigma_x2);
  return s;
}

}  // namespace dfcov::ctrl
