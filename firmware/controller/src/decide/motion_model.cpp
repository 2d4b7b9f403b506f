#include "dfcov/controller/decide/motion_model.hpp"

#include <cmath>

namespace dfcov::ctrl {

Pose predict_pose(const Pose& pose, const Command& command, double period_s) {
  Pose next = pose;
  const double turn_rad = command.turn_radps * period_s;
  next.theta_rad = wrap_angle_rad(pose.theta_rad + turn_rad);
  if (command.dynamics == DynamicsKind::single_integrator) {
    next.x_m += command.velocity_mps.x() * period_s;
    next.y_m += command.velocity_mps.y() * period_s;
    return next;
  }
  const double distance_m = command.forward_mps * period_s;
  if (std::fabs(turn_rad) < 1e-9) {
    // The arc formula below divides by ω·T; for a straight step use its limit.
    next.x_m += distance_m * std::cos(pose.theta_rad + 0.5 * turn_rad);
    next.y_m += distance_m * std::sin(pose.theta_rad + 0.5 * turn_rad);
    return next;
  }
  const double radius_m = distance_m / turn_rad;
  next.x_m += radius_m * (std::sin(pose.theta_rad + turn_rad) - std::sin(pose.theta_rad));
  next.y_m += radius_m * (std::cos(pose.theta_rad) - std::cos(pose.theta_rad + turn_rad));
  return next;
}

}  // namespace dfcov::ctrl
