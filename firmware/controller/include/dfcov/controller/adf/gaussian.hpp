#pragma once
// Gaussian ADF (1.2): d = A·exp(−½ (Rθ Δ)ᵀ Σ⁻¹ (Rθ Δ)), Δ = q − Sp, Σ = diag(σx², σy²).
#include "dfcov/controller/adf/adf.hpp"

namespace dfcov::ctrl {

double gaussian_value(const PreparedAdf& adf, const Vec2& q);
AdfSample gaussian_sample(const PreparedAdf& adf, const Vec2& q);

}  // namespace dfcov::ctrl
