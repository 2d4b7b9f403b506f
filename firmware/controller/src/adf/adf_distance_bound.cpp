#include "dfcov/controller/adf/adf_distance_bound.hpp"

#include <algorithm>
#include <cmath>

#include "dfcov/controller/adf/adf.hpp"

namespace dfcov::ctrl {

// Along the straight move from the pose to any pose within reach r and turn τ, a cell at
// distance ρ stays between ρ − r and ρ + r of the position. With G(z) = e^(−z²/2σ²):
//   isotropic Gaussian  |∇d| = A·G·z/σ², no heading term;
//   field of view       |∇d| ≤ A·G·(z/σ² + k/2), |∂d/∂θ| ≤ A·G·k·z/2 (adf_change_bound's terms
//                       at distance z instead of their maxima).
// So |δd| ≤ sup over z ∈ [ρ − r, ρ + r] of F(z) = A·G(z)·(α + β·z), α = r·k/2, β = r/σ² + τ·k/2
// (α = 0, β = r/σ² for the Gaussian). F is unimodal with its peak at z*, the root of
// β·z² + α·z − β·σ² = 0, so the bound B(ρ) rises to F(z*), stays there while z* is within
// reach of ρ, and falls; its largest value over a bin [u, v] is B at z* clamped to the bin.
// Cells that may enter or leave the truncated window add its edge value (adf_edge_value).
void AdfDistanceBound::set(const AdfParams& p, double reach_m, double turn_rad, double cell_m) {
  params_ = p;
  reach_m_ = reach_m;
  turn_rad_ = turn_rad;
  cell_m_ = cell_m;
  largest_ = adf_period_bound(p, reach_m, turn_rad);
  const bool isotropic_gaussian = p.kind == AdfKind::gaussian && p.sigma_x_m == p.sigma_y_m;
  radial_ = isotropic_gaussian || p.kind == AdfKind::field_of_view;
  if (!radial_) return;
  const double sigma = p.sigma_x_m;
  const double half_window = p.window_sigmas * sigma;
  const double k = p.kind == AdfKind::field_of_view ? p.fov_slope_per_m : 0.0;
  const double alpha = reach_m * 0.5 * k;
  const double beta = reach_m / (sigma * sigma) + turn_rad * 0.5 * k;
  const double peak = beta > 0.0 ? (-alpha + std::sqrt(alpha * alpha + 4.0 * beta * beta * sigma * sigma)) / (2.0 * beta) : 0.0;
  peak_m_ = peak;
  const auto f = [&](double z) { return p.amplitude * std::exp(-0.5 * z * z / (sigma * sigma)) * (alpha + beta * z); };
  const auto bound = [&](double rho) { return f(std::clamp(peak, std::max(0.0, rho - reach_m), rho + reach_m)); };
  // The farthest cell centre of the window grown by the reach and a cell (WorkArea::prepare).
  const double farthest = std::sqrt(2.0) * (half_window + reach_m + 2.0 * cell_m);
  const double width = farthest / static_cast<double>(kDistanceBoundBins);
  per_bin_ = 1.0 / width;
  for (std::size_t b = 0; b < kDistanceBoundBins; ++b) {
    const double u = width * static_cast<double>(b);
    by_distance_[b] = bound(std::clamp(peak, u, u + width));
  }
  edge_from_m_ = half_window - reach_m - cell_m;
  edge_value_ = adf_edge_value(p, reach_m);
}

bool AdfDistanceBound::made_for(const AdfParams& p, double reach_m, double turn_rad, double cell_m) const {
  return reach_m == reach_m_ && turn_rad == turn_rad_ && cell_m == cell_m_ && same_adf_params(p, params_);
}

double AdfDistanceBound::over(double lo_m, double hi_m, double linf_hi_m) const {
  if (!radial_) return largest_;
  // The bound is unimodal in the distance, with its peak on the plateau around peak_m_.
  double b = bin_value(std::clamp(peak_m_, lo_m, hi_m));
  if (linf_hi_m >= edge_from_m_) b += edge_value_;
  return std::min(b, largest_);
}

}  // namespace dfcov::ctrl
