#pragma once
// The connectivity term of the control law (docs/framework.md §12.3): the barrier
// V(λ2) = coth(λ2 − ε) on the estimate, whose pose gradient k_c·V'(λ̂2)·∂λ̂2/∂p_i is added to
// the other terms' before saturation and the guards. V' = −1/sinh²(λ̂2 − ε) < 0, so descending
// it raises λ2: it pulls agents together only as λ̂2 approaches ε.
#include "dfcov/common/geometry.hpp"
#include "dfcov/controller/connect/connectivity_params.hpp"

namespace dfcov::ctrl {

// dV/dλ2 at the estimate, with λ̂2 − ε taken at least barrier_floor (so a low or wrong
// estimate gives the strongest pull, never a non-finite one).
double connectivity_barrier_slope(const ConnectivityParams& params, double lambda2_estimate);

// k_c·V'(λ̂2)·∂λ̂2/∂p_i: the term's position gradient, to add to the total gradient.
Vec2 connectivity_gradient(const ConnectivityParams& params, double lambda2_estimate, const Vec2& lambda2_gradient);

}  // namespace dfcov::ctrl
