#include "dfcov/controller/decide/step_guard.hpp"

#include <algorithm>
#include <cmath>

namespace dfcov::ctrl {

namespace {
// max over ψ in the interval [start, start + sweep] of cos(ψ − target).
double max_cos_over_interval(double start_rad, double sweep_rad, double target_rad) {
  if (sweep_rad < 0.0) {
    start_rad += sweep_rad;
    sweep_rad = -sweep_rad;
  }
  if (sweep_rad >= 2.0 * kPi) return 1.0;
  // Where the target direction lies in the swept interval, the cosine reaches 1.
  double offset = std::fmod(target_rad - start_rad, 2.0 * kPi);
  if (offset < 0.0) offset += 2.0 * kPi;
  if (offset <= sweep_rad) return 1.0;
  return std::max(std::cos(start_rad - target_rad), std::cos(start_rad + sweep_rad - target_rad));
}
}  // namespace

Status validate(const StepGuardParams& params) {
  if (!std::isfinite(params.safety_m) || !std::isfinite(params.period_s) ||
      !std::isfinite(params.share)) {
    return Status::not_finite;
  }
  if (params.safety_m <= 0.0 || params.period_s <= 0.0) return Status::invalid_argument;
  return params.share > 0.0 && params.share < 0.5 ? Status::ok : Status::invalid_argument;
}

double approach_bound_m(const Pose& pose, const Command& command, double period_s,
                        double towards_rad, double cone_rad) {
  if (command.dynamics == DynamicsKind::single_integrator) {
    // Straight line: the projection grows linearly, so the end of the step is the worst.
    const double speed = command.velocity_mps.norm();
    if (speed == 0.0) return 0.0;
    if (cone_rad == 0.0) {
      const Vec2 direction(std::cos(towards_rad), std::sin(towards_rad));
      return std::max(0.0, command.velocity_mps.dot(direction) * period_s);
    }
    const double off = std::fabs(wrap_angle_rad(std::atan2(command.velocity_mps.y(), command.velocity_mps.x()) - towards_rad));
    return speed * period_s * std::max(0.0, std::cos(std::max(0.0, off - cone_rad)));
  }
  // Unicycle: the velocity direction sweeps [θ, θ + ω T]; the projection of the displacement
  // at any instant is at most |v|·T times the largest cosine met on that sweep, widened by
  // the cone on both sides.
  double heading = pose.theta_rad;
  if (command.forward_mps < 0.0) heading += kPi;
  double start = heading;
  double sweep = command.turn_radps * period_s;
  if (sweep < 0.0) {
    start += sweep;
    sweep = -sweep;
  }
  const double cos_max = max_cos_over_interval(start - cone_rad, sweep + 2.0 * cone_rad, towards_rad);
  return std::fabs(command.forward_mps) * period_s * std::max(0.0, cos_max);
}

double step_guard_scale(const StepGuardParams& params, const Pose& pose, const Command& command,
                        Span<const Vec2> neighbours) {
  double scale = 1.0;
  for (const Vec2& other : neighbours) {
    const GuardBody body{other, 0.0};
    scale = std::min(scale, step_guard_scale(params, pose, command, Span<const GuardBody>(&body, 1)));
  }
  return scale;
}

double step_guard_scale(const StepGuardParams& params, const Pose& pose, const Command& command,
                        Span<const GuardBody> bodies) {
  double scale = 1.0;
  const Vec2 own = pose.position();
  for (const GuardBody& body : bodies) {
    const Vec2 delta = body.position - own;
    const double distance_m = delta.norm();
    const double uncertainty_m = std::max(0.0, body.uncertainty_m);
    // Coincident, or so uncertain that it may be anywhere: no direction is safe.
    const bool anywhere = distance_m == 0.0 || uncertainty_m >= distance_m;
    const double towards_rad = distance_m == 0.0 ? 0.0 : std::atan2(delta.y(), delta.x());
    const double cone_rad = anywhere ? kPi : std::asin(uncertainty_m / distance_m);
    const double approach_m = approach_bound_m(pose, command, params.period_s, towards_rad, cone_rad);
    if (approach_m <= 0.0) continue;
    const double allowance_m = params.share * (distance_m - uncertainty_m - params.safety_m);
    if (allowance_m <= 0.0) return 0.0;
    // Scaling the command shrinks both |v| and the heading sweep, so the bound scales at
    // least linearly: the factor below is conservative.
    if (approach_m > allowance_m) scale = std::min(scale, allowance_m / approach_m);
  }
  return scale;
}

}  // namespace dfcov::ctrl
