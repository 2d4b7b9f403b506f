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
  // The arc's chord has length v·T·sin(ωT/2)/(ωT/2) and points along θ + ωT/2. Written this
  // way it needs no division by ω and loses no precision for small turns.
  const double distance_m = command.forward_mps * period_s;
  const double half_turn_rad = 0.5 * turn_rad;
  const double chord_factor = std::fabs(half_turn_rad) < 1e-4
                                  ? 1.0 - half_turn_rad * half_turn_rad / 6.0
                                  : std::sin(half_turn_rad) / half_turn_rad;
  next.x_m += distance_m * chord_factor * std::cos(pose.theta_rad + half_turn_rad);
  next.y_m += distance_m * chord_factor * std::sin(pose.theta_rad + half_turn_rad);
  return next;
}

}  // namespace dfcov::ctrl
