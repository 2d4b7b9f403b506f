#include "dfcov/controller/decide/obstacle_term.hpp"

#include <cmath>
#include <limits>

namespace dfcov::ctrl {

Status validate(const ObstacleRadii& radii) {
  if (!std::isfinite(radii.safety_m) || !std::isfinite(radii.detection_m)) return Status::not_finite;
  if (!(radii.safety_m > 0.0) || !(radii.detection_m > radii.safety_m)) return Status::invalid_argument;
  return Status::ok;
}

double obstacle_barrier(const ObstacleRadii& radii, double distance_m) {
  if (distance_m >= radii.detection_m) return 0.0;
  if (distance_m <= radii.safety_m) return std::numeric_limits<double>::infinity();
  const double rho2 = distance_m * distance_m;
  const double ratio = (rho2 - radii.detection_m * radii.detection_m) / (rho2 - radii.safety_m * radii.safety_m);
  return ratio * ratio;  // ratio < 0 on (r_o, R_o): the min(0, ·) is implied
}

ObstacleTerm obstacle_term(const ObstacleRadii& radii, const Vec2& own, Span<const Vec2> points) {
  const double r2 = radii.safety_m * radii.safety_m;
  const double big_r2 = radii.detection_m * radii.detection_m;
  const double floor_rho2 = r2 * 1.000002;  // (1.000001 r_o)²
  ObstacleTerm term;
  double nearest2 = std::numeric_limits<double>::infinity();
  for (const Vec2& point : points) {
    const Vec2 delta = own - point;
    double rho2 = delta.squaredNorm();
    nearest2 = std::fmin(nearest2, rho2);
    if (rho2 >= big_r2) continue;
    term.value += obstacle_barrier(radii, std::sqrt(rho2));
    if (rho2 == 0.0) continue;
    Vec2 offset = delta;
    if (rho2 < floor_rho2) {
      offset = delta * std::sqrt(floor_rho2 / rho2);
      rho2 = floor_rho2;
    }
    const double gap = rho2 - r2;
    // dl/d(ρ²) = 2(ρ² − R²)(R² − r²)/(ρ² − r²)³ and d(ρ²)/dq = 2(q − o).
    term.gradient += 4.0 * (big_r2 - r2) * (rho2 - big_r2) / (gap * gap * gap) * offset;
  }
  term.nearest_m = std::sqrt(nearest2);
  return term;
}

}  // namespace dfcov::ctrl
