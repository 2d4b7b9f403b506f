#pragma once
// Poses and positions. Lengths in metres, angles in radians.
#include <Eigen/Core>
#include <cmath>

namespace dfcov {

using Vec2 = Eigen::Matrix<double, 2, 1>;
using Vec3 = Eigen::Matrix<double, 3, 1>;

constexpr double kPi = 3.14159265358979323846;

// p = [x, y, θ]; q = S p = [x, y].
struct Pose {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;

  Vec2 position() const { return Vec2(x_m, y_m); }
};

inline bool is_finite(double v) { return std::isfinite(v); }
inline bool is_finite(const Pose& p) {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.theta_rad);
}
inline bool is_finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }
inline bool is_finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Wraps an angle into (−π, π].
inline double wrap_angle_rad(double angle_rad) {
  double wrapped = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (wrapped < 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

// Axis-aligned rectangle in world coordinates.
struct Box {
  double min_x_m = 0.0;
  double min_y_m = 0.0;
  double max_x_m = 0.0;
  double max_y_m = 0.0;

  bool overlaps(const Box& other) const {
    return min_x_m <= other.max_x_m && other.min_x_m <= max_x_m && min_y_m <= other.max_y_m &&
           other.min_y_m <= max_y_m;
  }
};

}  // namespace dfcov
