#pragma once
// Obstacle avoidance with proximity sensors (thesis Ch. 3): every remembered obstacle point o_k
// (sense/obstacle_memory.hpp) is a barrier of the collision term's form,
//   l_o(ρ) = (min(0, (ρ² − R_o²)/(ρ² − r_o²)))²,  ρ = ‖q_i − o_k‖,  r_o < R_o,
// and the control input is u_o = −γ_o·Σ_k ∂l_o/∂p_i. Unlike a pair of agents, a point is not
// another agent holding the same barrier, so each point counts once.
#include "dfcov/common/geometry.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/common/status.hpp"

namespace dfcov::ctrl {

struct ObstacleRadii {
  double safety_m = 0.5;     // r_o: no agent may ever be this close to an obstacle point
  double detection_m = 1.0;  // R_o > r_o: the barrier acts only inside it (≤ the sensor's range)
};

Status validate(const ObstacleRadii& radii);

// l_o(ρ): 0 for ρ ≥ R_o, C¹ there, decreasing and unbounded as ρ → r_o⁺. At ρ ≤ r_o it is
// +inf, not the 0 the formula gives there: an agent that close has collided, and a caller
// comparing potentials (a descent check) must never read that state as cheap. Such a caller
// treats the case explicitly, as descent_check does for pairs.
double obstacle_barrier(const ObstacleRadii& radii, double distance_m);

struct ObstacleTerm {
  double value = 0.0;               // Σ_k l_o(‖q − o_k‖)
  Vec2 gradient = Vec2::Zero();     // Σ_k ∂l_o/∂q; the θ part of ∂/∂p is 0
  double nearest_m = 0.0;           // distance to the nearest point (+inf with none)
};

// Over `points` (those near the agent; farther ones add nothing). A point at or inside r_o
// (sensing error, or an obstacle faster than its bound) pushes as if at 1.000001·r_o along the
// true direction, so the gradient stays finite and points away; value is then +inf. A point
// exactly at q gives no direction and adds no gradient.
ObstacleTerm obstacle_term(const ObstacleRadii& radii, const Vec2& own, Span<const Vec2> points);

}  // namespace dfcov::ctrl
