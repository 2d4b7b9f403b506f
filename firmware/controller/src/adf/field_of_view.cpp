#include "dfcov/controller/adf/field_of_view.hpp"

#include <cmath>

#include "dfcov/controller/adf/gaussian.hpp"

namespace dfcov::ctrl {

namespace {
double logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }
}  // namespace

AdfSample fov_shape(const PreparedAdf& adf, const Vec2& q) {
  const double dx = q.x() - adf.pose.x_m;
  const double dy = q.y() - adf.pose.y_m;
  const double c = adf.cos_theta;
  const double s = adf.sin_theta;
  // (1.4)–(1.5) with cos(θ − π/2) = sin θ and sin(θ − π/2) = −cos θ:
  // r2 is the distance ahead along the heading, r1 the distance to its right.
  const double r1 = dx * s - dy * c;
  const double r2 = dx * c + dy * s;
  const double ch = adf.cos_half_fov;
  const double sh = adf.sin_half_fov;
  const double k = adf.params.fov_slope_per_m;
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

AdfSample fov_shape(const AdfParams& params, const Pose& pose, const Vec2& q) {
  return fov_shape(prepare_adf(params, pose), q);
}

double field_of_view_value(const PreparedAdf& adf, const Vec2& q) {
  // The Gaussian factor first: far from the agent it is ~0 and the sigmoids need not be known.
  const double gaussian = gaussian_value(adf, q);
  if (gaussian == 0.0) return 0.0;
  return gaussian * fov_shape(adf, q).value;
}

AdfSample field_of_view_sample(const PreparedAdf& adf, const Vec2& q) {
  const AdfSample g = gaussian_sample(adf, q);
  const AdfSample f = fov_shape(adf, q);
  AdfSample out;
  out.value = g.value * f.value;
  out.gradient = g.gradient * f.value + g.value * f.gradient;
  return out;
}

}  // namespace dfcov::ctrl
