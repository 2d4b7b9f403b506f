#pragma once
// Parameters of an Agent Descriptor Function (docs/framework.md §2). One plain struct for every
// kind, so it can be broadcast to neighbours as a fixed-size message.
#include <cstdint>

#include "dfcov/common/status.hpp"

namespace dfcov::ctrl {

enum class AdfKind : std::uint8_t {
  gaussian = 0,       // (1.2), anisotropic and oriented when sigma_x ≠ sigma_y
  field_of_view = 1,  // (1.6): isotropic Gaussian × f_FOV (1.3)
  polynomial = 2,     // A(‖q − Sp‖² − ρ²)²/ρ⁴ inside radius ρ (compact support)
};

struct AdfParams {
  AdfKind kind = AdfKind::gaussian;
  double amplitude = 1.0;        // A, the peak value
  double sigma_x_m = 1.0;        // standard deviation along the heading (Gaussian, FoV)
  double sigma_y_m = 1.0;        // standard deviation across the heading (Gaussian)
  double fov_slope_per_m = 2.0;  // k: steepness of the field-of-view borders
  double fov_angle_rad = 1.5707963267948966;  // φ: full angular span of the view
  double radius_m = 1.0;         // ρ: support radius of the polynomial ADF
  double window_sigmas = 4.0;    // half-width of a Gaussian window in standard deviations
};

// Checks every parameter of the given kind: finite, positive where it must be.
Status validate(const AdfParams& params);

// True when the ADF does not depend on the heading θ, so ∂ξ/∂θ vanishes.
bool is_heading_invariant(const AdfParams& params);

// Every field equal: the two describe the same ADF, bit for bit.
inline bool same_adf_params(const AdfParams& a, const AdfParams& b) {
  return a.kind == b.kind && a.amplitude == b.amplitude && a.sigma_x_m == b.sigma_x_m && a.sigma_y_m == b.sigma_y_m &&
         a.fov_slope_per_m == b.fov_slope_per_m && a.fov_angle_rad == b.fov_angle_rad && a.radius_m == b.radius_m &&
         a.window_sigmas == b.window_sigmas;
}

}  // namespace dfcov::ctrl
