#include "dfcov/controller/adf/adf.hpp"

#include <algorithm>
#include <cmath>

#include "dfcov/controller/adf/field_of_view.hpp"
#include "dfcov/controller/adf/gaussian.hpp"
#include "dfcov/controller/adf/polynomial.hpp"

namespace dfcov::ctrl {

namespace {
bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }
}  // namespace

Status validate(const AdfParams& p) {
  const double numbers[] = {p.amplitude,       p.sigma_x_m,     p.sigma_y_m,  p.fov_slope_per_m,
                            p.fov_angle_rad,   p.radius_m,      p.window_sigmas};
  for (double v : numbers) {
    if (!std::isfinite(v)) return Status::not_finite;
  }
  if (!positive_finite(p.amplitude)) return Status::invalid_argument;
  switch (p.kind) {
    case AdfKind::gaussian:
      if (!positive_finite(p.sigma_x_m) || !positive_finite(p.sigma_y_m)) {
        return Status::invalid_argument;
      }
      break;
    case AdfKind::field_of_view:
      if (!positive_finite(p.sigma_x_m) || !positive_finite(p.fov_slope_per_m)) {
        return Status::invalid_argument;
      }
      if (!(p.fov_angle_rad > 0.0 && p.fov_angle_rad <= 2.0 * kPi)) {
        return Status::invalid_argument;
      }
      break;
    case AdfKind::polynomial:
      if (!positive_finite(p.radius_m)) return Status::invalid_argument;
      return Status::ok;  // no window in sigmas
    default:
      return Status::invalid_argument;
  }
  if (!(p.window_sigmas >= 1.0 && p.window_sigmas <= 10.0)) return Status::invalid_argument;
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
  adf.cos_half_fov = std::cos(0.5 * params.fov_angle_rad);
  adf.sin_half_fov = std::sin(0.5 * params.fov_angle_rad);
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

}  // namespace dfcov::ctrl

#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"

namespace dfcov::ctrl {

void accumulate_adf(const GridSpec& grid, const PlacedAdf& placed, Span<double> coverage) {
  const PreparedAdf adf = prepare_adf(placed.params, placed.pose);
  const CellWindow w = grid.window_of(adf.window);
  for (std::int32_t row = w.row_begin; row < w.row_end; ++row) {
    for (std::int32_t col = w.col_begin; col < w.col_end; ++col) {
      coverage[grid.index(col, row)] += adf_value(adf, grid.cell_centre(col, row));
    }
  }
}

}  // namespace dfcov::ctrl
