#include "dfcov/drive/wheel_odometry.hpp"

#include <cmath>

namespace dfcov::drive {

namespace {

// Into (−π, π]. Angles already inside are left alone: wrap_angle_rad's fmod would round a tiny
// heading at the 1e-16 rad level on every update, and it returns −π for an odd multiple of π.
double normalized_heading_rad(double theta_rad) {
  if (theta_rad > -kPi && theta_rad <= kPi) return theta_rad;
  const double wrapped_rad = wrap_angle_rad(theta_rad);
  return wrapped_rad <= -kPi ? wrapped_rad + 2.0 * kPi : wrapped_rad;
}

}  // namespace

double sinc(double x) {
  if (std::fabs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return std::sin(x) / x;
}

Pose advance_along_arc(const Pose& pose, double forward_m, double turn_rad) {
  // The chord of the arc, 2R·sin(Δθ/2) = s·sinc(Δθ/2), points along the mid-heading: exact for
  // any turn and free of the R = s/Δθ blow-up when driving straight.
  const double half_turn_rad = 0.5 * turn_rad;
  const double chord_m = forward_m * sinc(half_turn_rad);
  const double mid_heading_rad = pose.theta_rad + half_turn_rad;
  Pose out;
  out.x_m = pose.x_m + chord_m * std::cos(mid_heading_rad);
  out.y_m = pose.y_m + chord_m * std::sin(mid_heading_rad);
  out.theta_rad = normalized_heading_rad(pose.theta_rad + turn_rad);
  return out;
}

Status WheelOdometry::configure(const BaseGeometry& geometry) {
  const Status valid = validate(geometry);
  if (!is_ok(valid)) return valid;
  *this = WheelOdometry{};
  geometry_ = geometry;
  configured_ = true;
  return Status::ok;
}

Status WheelOdometry::update(const WheelValues& positions_rev) {
  if (!configured_) return Status::not_configured;
  const std::size_t count = wheel_count(geometry_.kind);
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(positions_rev[i])) {
      ++rejected_;
      return Status::not_finite;
    }
  }
  if (!has_reference_) {
    reference_rev_ = positions_rev;
    has_reference_ = true;
    return Status::ok;
  }
  WheelValues delta_rev{};
  for (std::size_t i = 0; i < count; ++i) delta_rev[i] = positions_rev[i] - reference_rev_[i];
  // Forward kinematics is linear: wheel revolutions in, body metres and radians out.
  BodyVelocity step;
  const Status moved = body_from_wheel_speeds(geometry_, delta_rev, step);
  if (!is_ok(moved)) {
    ++rejected_;
    return moved;
  }
  if (geometry_.kind == BaseKind::differential) {
    pose_ = advance_along_arc(pose_, step.vx_mps, step.omega_radps);
  } else {
    const double mid_heading_rad = pose_.theta_rad + 0.5 * step.omega_radps;
    const double c = std::cos(mid_heading_rad);
    const double s = std::sin(mid_heading_rad);
    pose_.x_m += c * step.vx_mps - s * step.vy_mps;
    pose_.y_m += s * step.vx_mps + c * step.vy_mps;
    pose_.theta_rad = normalized_heading_rad(pose_.theta_rad + step.omega_radps);
  }
  reference_rev_ = positions_rev;
  ++updates_;
  return Status::ok;
}

Status WheelOdometry::reset(const Pose& pose) {
  if (!is_finite(pose)) return Status::not_finite;
  pose_ = pose;
  pose_.theta_rad = normalized_heading_rad(pose.theta_rad);
  return Status::ok;
}

}  // namespace dfcov::drive
