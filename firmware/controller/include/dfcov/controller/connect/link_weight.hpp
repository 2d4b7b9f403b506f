#pragma once
// The weight of the communication link between two agents at distance ρ (docs/framework.md
// §12.1): a_ij = exp(−ρ²/2σ_c²)·fade(ρ), fade a C¹ smoothstep from 1 at fade_share·R_com to 0
// at R_com, so the connectivity term is continuous when a link appears or breaks.
#include "dfcov/controller/connect/connectivity_params.hpp"

namespace dfcov::ctrl {

struct LinkWeight {
  double value = 0.0;        // a_ij ∈ [0, 1]
  double slope_per_m = 0.0;  // da_ij/dρ
};

LinkWeight link_weight(const ConnectivityParams& params, double distance_m);

}  // namespace dfcov::ctrl
