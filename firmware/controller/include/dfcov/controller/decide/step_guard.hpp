#pragma once
// Discrete-time safety. The barrier l of §5 protects only in continuous time: one explicit step
// can jump across r, after which l = 0 and nothing pushes back. The guard makes that
// impossible: every agent keeps the part of its next step that points towards a neighbour
// below `share` (< ½) of the gap ρ − r. Because ‖d + Δ_j − Δ_i‖ ≥ (d + Δ_j − Δ_i)·d̂ for the
// unit vector d̂ of d = q_j − q_i, two agents that both obey it end the step at least
// (1 − 2·share)(ρ − r) + r > r apart, whatever they do sideways, and so at every point of the
// step. The whole command is scaled by one factor, so its direction is kept.
//
// A neighbour's pose may be old (radio, DDS): age·v_max bounds how far it has moved since,
// so the guard works with the lower bound ρ̃ = ρ − v_max·age of the distance and with every
// direction the neighbour can be in, a cone of half-angle asin(v_max·age/ρ) around the one
// seen (docs/framework.md §9.1).
#include "dfcov/common/span.hpp"
#include "dfcov/controller/decide/input_mapping.hpp"

namespace dfcov::ctrl {

struct StepGuardParams {
  double safety_m = 0.5;  // r
  double period_s = 0.05;  // length of the step the command will be held for
  double share = 0.45;    // fraction of the gap one agent may close in one step, in (0, ½)
};

Status validate(const StepGuardParams& params);

// A body to keep clear of: where it was seen and how far it may be from there now.
struct GuardBody {
  Vec2 position = Vec2::Zero();
  double uncertainty_m = 0.0;  // v_max·age of the sighting, ≥ 0
};

// The largest factor in [0, 1] by which `command` may be scaled.
double step_guard_scale(const StepGuardParams& params, const Pose& pose, const Command& command,
                        Span<const GuardBody> bodies);
// The same for bodies seen at this instant.
double step_guard_scale(const StepGuardParams& params, const Pose& pose, const Command& command,
                        Span<const Vec2> neighbours);

// Upper bound of the displacement towards any direction within `cone_rad` of `towards_rad`
// reached at any instant of a step of length period_s under `command` (exact for a single
// integrator; for a unicycle the bound covers the whole arc).
double approach_bound_m(const Pose& pose, const Command& command, double period_s,
                        double towards_rad, double cone_rad = 0.0);

}  // namespace dfcov::ctrl
