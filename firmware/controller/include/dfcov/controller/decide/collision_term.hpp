#pragma once
// Collision avoidance (docs/framework.md §6, thesis (2.9)–(2.13)): a barrier that is zero beyond
// the detection radius R and grows without bound as the distance falls to the safety radius r.
#include "dfcov/common/geometry.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/common/status.hpp"

namespace dfcov::ctrl {

struct CollisionRadii {
  double safety_m = 0.5;     // r: no two agents may ever be closer
  double detection_m = 1.0;  // R > r: the barrier acts only inside it
};

Status validate(const CollisionRadii& radii);

// l(ρ) = (min(0, (ρ² − R²)/(ρ² − r²)))²: 0 beyond R, unbounded as ρ → r⁺, and 0 again at
// ρ ≤ r (where the pair has already collided; see descent_check for how that is treated).
double collision_barrier(const CollisionRadii& radii, double distance_m);

// ∂v/∂q_i of v = Σ_i Σ_{j≠i} l(‖q_i − q_j‖) (2.12): every pair counts twice in v.
// A neighbour at or inside r (only possible through sensing error) pushes with the value the
// barrier has at 1.000001·r, so the result stays finite and still points away.
Vec2 collision_gradient(const CollisionRadii& radii, const Vec2& own, Span<const Vec2> neighbours);

}  // namespace dfcov::ctrl
