#pragma once
// Discrete-time safety. The barrier l of §5 protects only in continuous time: one explicit step
// can jump across r, after which l = 0 and nothing pushes back. The guard makes that
// impossible: every agent keeps the part of its next step that points towards a neighbour
// below `share` (< ½) of the gap ρ − r. Because ‖d + Δ_j − Δ_i‖ ≥ (d + Δ_j − Δ_i)·d̂ for the
// unit vector d̂ of d = q_j − q_i, two agents that both obey it end the step at least
// (1 − 2·share)(ρ − r) + r > r apart, whatever they do sideways, and so at every point of the
// step. The whole command is scaled by one factor, so its direction is kept.
#include "dfcov/common/span.hpp"
#include "dfcov/controller/decide/input_mapping.hpp"

namespace dfcov::ctrl {

struct StepGuardParams {
  double safety_m = 0.5;  // r
  double period_s = 0.05;  // length of the step the command will be held for
  double share = 0.45;    // fraction of the gap one agent may close in one step, in (0, ½)
};

Status validate(const StepGuardParams& params);

// The largest factor in [0, 1] by which `command` may be scaled; neighbours are positions.
double step_guard_scale(const StepGuardParams& params, const Pose& pose, const Command& command,
                        Span<const Vec2> neighbours);

// Upper bound of the displacement towards direction `towards_rad` reached at any instant of a
// step of length period_s under `command` (exact for a single integrator; for a unicycle the
// bound covers the whole arc).
double approach_bound_m(const Pose& pose, const Command& command, double period_s,
                        double towards_rad);

}  // namespace dfcov::ctrl
