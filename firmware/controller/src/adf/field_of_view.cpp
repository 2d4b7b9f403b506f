#include "dfcov/controller/adf/field_of_view.hpp"

#include <cmath>

#include "dfcov/controller/adf/gaussian.hpp"

namespace dfcov::ctrl {

namespace {
double logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

AdfParams isotropic(const AdfParams& params) {
  AdfParams iso = params;
  iso.sigma_y_m = params.sigma_x_m;
  return iso;
}
}  // namespace

AdfSample fov_shape(const AdfParams& params, const Pose& pose, const Vec2& q) {
  const double dx = q.x() - pose.x_m;
  const double dy = q.y() - pose.y_m;
  const double c = std::cos(pose.theta_rad);
  const double s = std::sin(pose.theta_rad);
  // (1.4)–(1.5) with cos(θ − π/2) = sin θ and sin(θ − π/2) = −cos θ:
  // r2 is the distance ahead along the heading, r1 the distance to its right.
  const double r1 = dx * s - dy * c;
  const double r2 = dx * c + dy * s;
  const double half = 0.5 * params.fov_angle_rad;
  const double ch = std::cos(half);
  const double sh = std::sin(half);
  const double k = params.fov_slope_per_m;
  const double s1 = logistic(k * (r1 * ch + r2 * sh));
  const double s2 = logistic(k * (-r1 * ch + r2 * sh));

  // ∂r1/∂(x, y, θ) = (−s, c, r2); ∂r2/∂(x, y, θ) = (−c, −s, −r1).
  const Vec3 dr1(-s, c, r2);
  const Vec3 dr2(-c, -s, -r1);
  const Vec3 du1 = k * (ch * dr1 + sh * dr2);
  const Vec3 du2 = k * (-ch * dr1 + sh * dr2);

  AdfSample out;
  out.value = s1 * s2;
  // s'(u) = s(u)(1 − s(u)), so ∂(s1 s2) = s1 s2 [(1 − s1) ∂u1 + (1 − s2) ∂u2].
  out.gradient = out.value * ((1.0 - s1) * du1 + (1.0 - s2) * du2);
  return out;
}

double field_of_view_value(const AdfParams& params, const Pose& pose, const Vec2& q) {
  return gaussian_value(isotropic(params), pose, q) * fov_shape(params, pose, q).value;
}

AdfSample field_of_view_sample(const AdfParams& params, const Pose& pose, const Vec2& q) {
  const AdfSample g = gaussian_sample(isotropic(params), pose, q);
  const AdfSample f = fov_shape(params, pose, q);
  AdfSample out;
  out.value = g.value * f.value;
  out.gradient = g.gradient * f.value + g.value * f.gradient;
  return out;
}

}  // namespace dfcov::ctrl
