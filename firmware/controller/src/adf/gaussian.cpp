#include "dfcov/controller/adf/gaussian.hpp"

#include <cmath>

namespace dfcov::ctrl {

namespace {
// Offsets of q in the agent's frame: a along the heading, b across it (Rθ Δ).
struct BodyOffset {
  double dx, dy, cos_t, sin_t, a, b;
};
BodyOffset body_offset(const Pose& pose, const Vec2& q) {
  BodyOffset o{};
  o.dx = q.x() - pose.x_m;
  o.dy = q.y() - pose.y_m;
  o.cos_t = std::cos(pose.theta_rad);
  o.sin_t = std::sin(pose.theta_rad);
  o.a = o.cos_t * o.dx + o.sin_t * o.dy;
  o.b = -o.sin_t * o.dx + o.cos_t * o.dy;
  return o;
}
}  // namespace

double gaussian_value(const AdfParams& params, const Pose& pose, const Vec2& q) {
  const BodyOffset o = body_offset(pose, q);
  const double inv_sx2 = 1.0 / (params.sigma_x_m * params.sigma_x_m);
  const double inv_sy2 = 1.0 / (params.sigma_y_m * params.sigma_y_m);
  return params.amplitude * std::exp(-0.5 * (o.a * o.a * inv_sx2 + o.b * o.b * inv_sy2));
}

AdfSample gaussian_sample(const AdfParams& params, const Pose& pose, const Vec2& q) {
  const BodyOffset o = body_offset(pose, q);
  const double inv_sx2 = 1.0 / (params.sigma_x_m * params.sigma_x_m);
  const double inv_sy2 = 1.0 / (params.sigma_y_m * params.sigma_y_m);
  AdfSample s;
  s.value = params.amplitude * std::exp(-0.5 * (o.a * o.a * inv_sx2 + o.b * o.b * inv_sy2));
  // With a = c·Δx + s·Δy, b = −s·Δx + c·Δy and Δ = q − Sp:
  //   ∂a/∂x = −c, ∂b/∂x = s, ∂a/∂y = −s, ∂b/∂y = −c, ∂a/∂θ = b, ∂b/∂θ = −a.
  const double wa = o.a * inv_sx2;
  const double wb = o.b * inv_sy2;
  s.gradient.x() = s.value * (wa * o.cos_t - wb * o.sin_t);
  s.gradient.y() = s.value * (wa * o.sin_t + wb * o.cos_t);
  s.gradient.z() = s.value * o.a * o.b * (inv_sy2 - inv_sx2);
  return s;
}

}  // namespace dfcov::ctrl
