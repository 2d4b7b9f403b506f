#include "dfcov/controller/decide/collision_term.hpp"

#include <cmath>

namespace dfcov::ctrl {

Status validate(const CollisionRadii& radii) {
  if (!std::isfinite(radii.safety_m) || !std::isfinite(radii.detection_m)) {
    return Status::not_finite;
  }
  if (radii.safety_m <= 0.0 || radii.detection_m <= radii.safety_m) {
    return Status::invalid_argument;
  }
  return Status::ok;
}

double collision_barrier(const CollisionRadii& radii, double distance_m) {
  if (distance_m >= radii.detection_m) return 0.0;
  const double rho2 = distance_m * distance_m;
  const double r2 = radii.safety_m * radii.safety_m;
  const double big_r2 = radii.detection_m * radii.detection_m;
  // (2.9) as written: the min(0, ·) makes l vanish inside r (the ratio turns positive there),
  // so nothing downstream may read a smaller l as "safer" once r is crossed; the step guard
  // keeps every pair outside r, and the descent check refuses a step that ends inside it.
  const double ratio = std::fmin(0.0, (rho2 - big_r2) / (rho2 - r2));
  return ratio * ratio;
}

Vec2 collision_gradient(const CollisionRadii& radii, const Vec2& own, Span<const Vec2> neighbours) {
  const double r2 = radii.safety_m * radii.safety_m;
  const double big_r2 = radii.detection_m * radii.detection_m;
  const double floor_rho2 = r2 * 1.000002;  // (1.000001 r)²
  Vec2 gradient = Vec2::Zero();
  for (const Vec2& other : neighbours) {
    const Vec2 delta = own - other;
    double rho2 = delta.squaredNorm();
    if (rho2 >= big_r2 || rho2 == 0.0) continue;
    Vec2 offset = delta;
    if (rho2 < floor_rho2) {
      // Push as from the floor distance, along the true direction, however deep the intrusion.
      offset = delta * std::sqrt(floor_rho2 / rho2);
      rho2 = floor_rho2;
    }
    const double gap = rho2 - r2;
    gradient += 2.0 * 4.0 * (big_r2 - r2) * (rho2 - big_r2) / (gap * gap * gap) * offset;
  }
  return gradient;
}

}  // namespace dfcov::ctrl
