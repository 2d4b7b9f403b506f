#pragma once
// Discrete-time descent (docs/framework.md §9.2). The continuous law makes the team potential
// Φ = βξ + γv decrease, but one explicit step can overshoot where Φ curves faster than the
// period allows, and every neighbour moves in the same tick. Before a command is sent the
// agent predicts its next pose and evaluates
//   - its own change Δ_i of Φ with the others held still, exactly, over its work area; and
//   - a charge for the cross terms with the neighbours' simultaneous moves: at a cell c the
//     mixed difference of f is at most L_c·|δ_i(c)|·|δ_j(c)| ≤ ½L_c(δ_i² + δ_j²), L_c bounding
//     f'' over the coverages reachable this period (0 where the penalty cannot be curved, found
//     from b_j(c), what the neighbour's pose, ADF and limits allow it to change); each agent
//     charges its own half for every neighbour that can change the cell, so the charge is
//     quadratic in its own step;
//   - for the barrier, pair by pair, the half of a convexity bound that depends on its own
//     move only (descent_check.cpp), so no neighbour's move needs to be known.
// When every agent's charged change is ≤ 0, Φ of the team cannot rise.
#include "dfcov/common/span.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/decide/collision_term.hpp"
#include "dfcov/controller/task/cost.hpp"

namespace dfcov::ctrl {

class WorkArea;

struct DescentParams {
  double coverage_gain = 1.0;   // β
  double collision_gain = 1.0;  // γ
  CollisionRadii radii{};
};

struct PotentialChange {
  double own = 0.0;          // β Δξ_i with the others held still
  double interaction = 0.0;  // β · the charge for the cross terms with the neighbours' moves
  double barrier = 0.0;      // γ · this agent's share of every pair's change of v
  // The change of the terms with no local bound, predicted to first order and filled by the
  // caller: the connectivity barrier (λ2 belongs to the whole graph, docs/framework.md §12.4)
  // and the obstacle barrier (§13).
  double first_order = 0.0;
  double charged() const { return own + interaction + barrier + first_order; }
};

// `work` must have been prepared for this tick and hold the own ADF at `now` (coverage_term).
// `bodies`: every other body within R + 2·(own reach) of the agent.
PotentialChange potential_change(WorkArea& work, const CostParams& cost, const AdfParams& own, const Pose& now,
                                 const Pose& next, Span<const Vec2> bodies, const DescentParams& params);

// A tighter charge for the same cross terms, for a step whose coarse charged change is > 0
// (it costs a pass over the work area per neighbour in reach): each neighbour's bound follows
// its distance from the cell (AdfDistanceBound), and a pair's share is ½L·[δ_i² − max(0, δ_i −
// b_j)²] on each side (docs/framework.md §9.2). Never above potential_change's `interaction`.
double refined_interaction(WorkArea& work, const CostParams& cost, const AdfParams& own, const Pose& now,
                           const Pose& next, double coverage_gain);

}  // namespace dfcov::ctrl
