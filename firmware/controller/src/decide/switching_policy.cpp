#include "dfcov/controller/decide/switching_policy.hpp"

#include <cmath>

namespace dfcov::ctrl {

const char* mode_name(Mode mode) {
  switch (mode) {
    case Mode::coverage: return "coverage";
    case Mode::stopped: return "stopped";
    case Mode::waypoint: return "waypoint";
    case Mode::idle: return "idle";
  }
  return "unknown";
}

Status validate(const SwitchingParams& p) {
  const double numbers[] = {p.stall_gradient,    p.recover_gradient, p.reach_m,       p.uncovered_share,
                            p.claim_exclusion_m, p.claim_timeout_s,  p.idle_recheck_s};
  for (double v : numbers) {
    if (!std::isfinite(v)) return Status::not_finite;
    if (v < 0.0) return Status::invalid_argument;
  }
  if (!(p.recover_gradient > p.stall_gradient) || !(p.reach_m > 0.0) || !(p.uncovered_share < 1.0)) {
    return Status::invalid_argument;
  }
  return Status::ok;
}

Switch decide_switch(const SwitchingParams& params, const SwitchingInput& in) {
  if (in.crowded) return Switch::stay;  // rule 1: safety
  switch (in.mode) {
    case Mode::coverage:
      // Rules 2 and 3: a local deadlock sends the agent to a waypoint, or to idle if none.
      return in.gradient_norm < params.stall_gradient ? Switch::find_waypoint : Switch::stay;
    case Mode::waypoint:
      if (in.gradient_norm > params.recover_gradient) return Switch::to_coverage;  // rule 4
      // Rules 5 and 6: a reached or covered waypoint is replaced, or the agent idles.
      return in.waypoint_reached || in.waypoint_covered ? Switch::find_waypoint : Switch::stay;
    case Mode::idle:
      if (in.gradient_norm > params.recover_gradient) return Switch::to_coverage;
      return in.recheck_due ? Switch::find_waypoint : Switch::stay;
    case Mode::stopped:
      return Switch::to_coverage;
  }
  return Switch::stay;
}

}  // namespace dfcov::ctrl
