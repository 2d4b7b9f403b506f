#include "dfcov/controller/adf/adf.hpp"

#include <algorithm>
#include <cmath>

#include "dfcov/controller/adf/field_of_view.hpp"
#include "dfcov/controller/adf/gaussian.hpp"
#include "dfcov/controller/adf/polynomial.hpp"

namespace dfcov::ctrl {

Status validate(const AdfParams& p) {
  for (const AdfRealField& row : kAdfRealFields) {
    if (!std::isfinite(p.*row.member)) return Status::not_finite;
  }
  if (p.kind != AdfKind::gaussian && p.kind != AdfKind::field_of_view && p.kind != AdfKind::polynomial) {
    return Status::invalid_argument;
  }
  for (const AdfRealField& row : kAdfRealFields) {
    if ((row.kinds & adf_kind_bit(p.kind)) != 0 && !within(row, p.*row.member)) return Status::invalid_argument;
  }
  return Status::ok;
}

bool is_heading_invariant(const AdfParams& p) {
  switch (p.kind) {
    case AdfKind::gaussian: return p.sigma_x_m == p.sigma_y_m;
    case AdfKind::field_of_view: return false;
    case AdfKind::polynomial: return true;
  }
  return false;
}

PreparedAdf prepare_adf(const AdfParams& params, const Pose& pose) {
  PreparedAdf adf;
  adf.params = params;
  adf.pose = pose;
  adf.window = adf_window(params, pose);
  adf.cos_theta = std::cos(pose.theta_rad);
  adf.sin_theta = std::sin(pose.theta_rad);
  adf.inv_sigma_x2 = 1.0 / (params.sigma_x_m * params.sigma_x_m);
  adf.inv_sigma_y2 = params.kind == AdfKind::field_of_view
                         ? adf.inv_sigma_x2
                         : 1.0 / (params.sigma_y_m * params.sigma_y_m);
  if (params.kind == AdfKind::field_of_view) {  // only the field of view reads them
    adf.cos_half_fov = std::cos(0.5 * params.fov_angle_rad);
    adf.sin_half_fov = std::sin(0.5 * params.fov_angle_rad);
  }
  return adf;
}

double adf_value(const PreparedAdf& adf, const Vec2& q) {
  switch (adf.params.kind) {
    case AdfKind::gaussian: return gaussian_value(adf, q);
    case AdfKind::field_of_view: return field_of_view_value(adf, q);
    case AdfKind::polynomial: return polynomial_value(adf, q);
  }
  return 0.0;
}

AdfSample adf_sample(const PreparedAdf& adf, const Vec2& q) {
  switch (adf.params.kind) {
    case AdfKind::gaussian: return gaussian_sample(adf, q);
    case AdfKind::field_of_view: return field_of_view_sample(adf, q);
    case AdfKind::polynomial: return polynomial_sample(adf, q);
  }
  return AdfSample{};
}

double adf_value(const AdfParams& params, const Pose& pose, const Vec2& q) {
  return adf_value(prepare_adf(params, pose), q);
}

AdfSample adf_sample(const AdfParams& params, const Pose& pose, const Vec2& q) {
  return adf_sample(prepare_adf(params, pose), q);
}

Box adf_window(const AdfParams& params, const Pose& pose) {
  double half_m = params.radius_m;
  if (params.kind != AdfKind::polynomial) {
    const double sigma = params.kind == AdfKind::gaussian
                             ? std::max(params.sigma_x_m, params.sigma_y_m)
                             : params.sigma_x_m;
    half_m = params.window_sigmas * sigma;
  }
  return Box{pose.x_m - half_m, pose.y_m - half_m, pose.x_m + half_m, pose.y_m + half_m};
}

AdfChangeBound adf_change_bound(const AdfParams& p) {
  // max over t ≥ 0 of t·e^(−t²/2) is e^(−1/2), reached at t = 1.
  constexpr double kInvSqrtE = 0.60653065971263342;
  constexpr double kInvE = 0.36787944117144233;
  AdfChangeBound bound;
  switch (p.kind) {
    case AdfKind::gaussian: {
      const double smallest = std::min(p.sigma_x_m, p.sigma_y_m);
      bound.per_m = p.amplitude * kInvSqrtE / smallest;
      // |∂d/∂θ| = d·|a·b|·|1/σy² − 1/σx²| and |a·b|·e^(−a²/2σx² − b²/2σy²) ≤ σx·σy/e.
      bound.per_rad = p.amplitude * std::fabs(1.0 / (p.sigma_y_m * p.sigma_y_m) - 1.0 / (p.sigma_x_m * p.sigma_x_m)) *
                      p.sigma_x_m * p.sigma_y_m * kInvE;
      return bound;
    }
    case AdfKind::field_of_view: {
      // d = g·f: |∇g| ≤ A/(σ√e); f = s1·s2 with |∇u| = k gives |∇f| ≤ k(s1(1−s1) + s2(1−s2)) ≤ k/2;
      // |∂u/∂θ| ≤ k·ρ, so |∂d/∂θ| ≤ (k/2)·A·ρ·e^(−ρ²/2σ²) ≤ A·k·σ/(2√e).
      const double k = p.fov_slope_per_m;
      bound.per_m = p.amplitude * (kInvSqrtE / p.sigma_x_m + 0.5 * k);
      bound.per_rad = p.amplitude * 0.5 * k * p.sigma_x_m * kInvSqrtE;
      return bound;
    }
    case AdfKind::polynomial:
      // |∂d/∂r| = 4A·r(ρ² − r²)/ρ⁴ is largest at r = ρ/√3: 8A/(3√3·ρ).
      bound.per_m = 8.0 * p.amplitude / (3.0 * std::sqrt(3.0) * p.radius_m);
      return bound;
  }
  return bound;
}

double adf_edge_value(const AdfParams& p, double reach_m) {
  if (p.kind == AdfKind::polynomial) {
    // The support is the disc of radius ρ inside the ±ρ window: only cells within reach of
    // the disc's edge can cross the window's edge, where d ≤ A((ρ − s)² − ρ²)²/ρ⁴.
    const double inner = std::max(0.0, p.radius_m - reach_m);
    const double rho2 = p.radius_m * p.radius_m;
    const double gap = inner * inner - rho2;
    return p.amplitude * gap * gap / (rho2 * rho2);
  }
  const double sigma = p.kind == AdfKind::gaussian ? std::max(p.sigma_x_m, p.sigma_y_m) : p.sigma_x_m;
  const double inner = std::max(0.0, p.window_sigmas * sigma - reach_m);
  return p.amplitude * std::exp(-0.5 * inner * inner / (sigma * sigma));
}

double adf_period_bound(const AdfParams& params, double reach_m, double turn_rad) {
  const AdfChangeBound rate = adf_change_bound(params);
  return rate.per_m * reach_m + rate.per_rad * turn_rad + adf_edge_value(params, reach_m);
}

}  // namespace dfcov::ctrl

#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/controller/adf/adf_raster.hpp"

namespace dfcov::ctrl {

void accumulate_adf(const GridSpec& grid, const PlacedAdf& placed, Span<double> coverage) {
  const PreparedAdf adf = prepare_adf(placed.params, placed.pose);
  if (coverage.size() < grid.cell_count()) return;
  if (add_adf(AdfRaster(adf, grid, grid.whole()), 1.0, CellBuffer{coverage.data(), grid.whole()})) return;
  const CellWindow w = grid.window_of(adf.window);  // wider than the row kernel: cell by cell
  for (std::int32_t row = w.row_begin; row < w.row_end; ++row) {
    for (std::int32_t col = w.col_begin; col < w.col_end; ++col) {
      coverage[grid.index(col, row)] += adf_value(adf, grid.cell_centre(col, row));
    }
  }
}

}  // namespace dfcov::ctrl
