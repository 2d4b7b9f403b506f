#pragma once
// Parameters of an Agent Descriptor Function (docs/framework.md §2). One plain struct for every
// kind, so it can be broadcast to neighbours as a fixed-size message.
#include <cstdint>

#include "dfcov/common/geometry.hpp"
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

// One row per real-valued parameter: its range and what it means. validate(), the scenario
// reader and the agent file reader all read these rows; nothing else spells the bounds.
// The ranges are physical, and narrow enough that no kernel can overflow: with σ ≥ 1e-6 m,
// 1/σ² is finite; with ρ ≥ 1e-6 m, A/ρ⁴ is; a peak of at most 1e6 summed over every cell of
// a window and every neighbour stays far below DBL_MAX.
struct AdfRealField {
  const char* key;  // the member's name, as the agent file and the messages spell it
  double AdfParams::*member;
  double min;
  double max;
  bool min_open;        // true: the value must be > min; false: ≥ min
  std::uint8_t kinds;   // bit k set: AdfKind k reads this parameter (validate checks it there)
  const char* doc;
};

constexpr std::uint8_t adf_kind_bit(AdfKind kind) { return static_cast<std::uint8_t>(1u << static_cast<unsigned>(kind)); }
inline constexpr std::uint8_t kAdfGaussianKinds = adf_kind_bit(AdfKind::gaussian) | adf_kind_bit(AdfKind::field_of_view);

inline constexpr AdfRealField kAdfRealFields[] = {
    {"amplitude", &AdfParams::amplitude, 0.0, 1e6, true,
     adf_kind_bit(AdfKind::gaussian) | adf_kind_bit(AdfKind::field_of_view) | adf_kind_bit(AdfKind::polynomial),
     "A, the peak value"},
    {"sigma_x_m", &AdfParams::sigma_x_m, 1e-6, 1e4, false, kAdfGaussianKinds,
     "m, the standard deviation (along the heading for an anisotropic Gaussian)"},
    {"sigma_y_m", &AdfParams::sigma_y_m, 1e-6, 1e4, false, adf_kind_bit(AdfKind::gaussian),
     "m, the Gaussian's standard deviation across the heading"},
    {"fov_slope_per_m", &AdfParams::fov_slope_per_m, 0.0, 1e4, true, adf_kind_bit(AdfKind::field_of_view),
     "k, 1/m, the steepness of the view's borders"},
    {"fov_angle_rad", &AdfParams::fov_angle_rad, 0.0, 2.0 * kPi, true,
     adf_kind_bit(AdfKind::field_of_view), "φ, rad, the view's full angular span"},
    {"radius_m", &AdfParams::radius_m, 1e-6, 1e4, false, adf_kind_bit(AdfKind::polynomial),
     "ρ, m, the polynomial ADF's support radius"},
    {"window_sigmas", &AdfParams::window_sigmas, 1.0, 10.0, false, kAdfGaussianKinds,
     "the window's half-width in standard deviations"},
};

// Whether v lies in the row's range (false for NaN).
constexpr bool within(const AdfRealField& row, double v) {
  return (row.min_open ? v > row.min : v >= row.min) && v <= row.max;
}

// not_finite when any parameter is NaN or infinite (read by the kind or not); invalid_argument
// for an unknown kind or a parameter the kind reads outside its row's range.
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
