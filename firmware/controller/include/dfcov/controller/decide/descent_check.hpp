#pragma once
// Discrete-time descent. The continuous law makes Φ = βξ + γv decrease, but one explicit step
// of gradient descent overshoots where Φ curves faster than the period allows (β·T·L > 2: a
// field-of-view agent rotating at its optimum chatters). Before a command is sent, the agent
// predicts its next pose and halves the command until its own potential does not increase,
// with the neighbours held where they are now.
#include "dfcov/common/span.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/decide/collision_term.hpp"
#include "dfcov/controller/task/cost.hpp"

namespace dfcov::ctrl {

class TaskField;

// Neighbours move in the same tick, so agent i's own change Δ_i is not the whole story: for a
// pair (i, j) whose ADFs change a cell by δ_i and δ_j, ξ changes by Δ_i + Δ_j plus a cross term
// of at most L·|δ_i||δ_j| ≤ (L/2)(δ_i² + δ_j²) at each cell both windows hold, L bounding f''.
// Each agent therefore charges itself (L/2)·Σ_c n_c·δ_i(c)², n_c the neighbours whose windows
// hold cell c; when every agent's charged change is ≤ 0, ξ of the whole team cannot rise.
struct PotentialChange {
  double own = 0.0;         // β Δξ_i + γ Δv_i with the neighbours held still
  double interaction = 0.0;  // β (L/2)·Σ n_c σ δ_i² A: the bound on the cross terms
  double charged() const { return own + interaction; }
};

// ξ is compared over the same cells (both windows), so a moving window does not count as a
// change. `penalty_curvature` is L, a bound of f'' over the errors that can occur.
PotentialChange potential_change(const TaskField& task, const CostParams& cost, Span<const float> weights,
                        const AdfParams& own, const Pose& now, const Pose& next,
                        Span<const PlacedAdf> neighbours, Span<const Vec2> nearby,
                        const CollisionRadii& radii, double coverage_gain, double collision_gain,
                        double penalty_curvature);

}  // namespace dfcov::ctrl
