#pragma once
// Compact polynomial ADF (Hussein & Stipanović): d = A(‖Δ‖² − ρ²)²/ρ⁴ for ‖Δ‖ < ρ, else 0.
// C¹ at the boundary, so its gradient is continuous and vanishes outside the disc.
#include "dfcov/controller/adf/adf.hpp"

namespace dfcov::ctrl {

double polynomial_value(const PreparedAdf& adf, const Vec2& q);
AdfSample polynomial_sample(const PreparedAdf& adf, const Vec2& q);

}  // namespace dfcov::ctrl
