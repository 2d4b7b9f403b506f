#include "dfcov/controller/adf/adf_raster.hpp"

#include <algorithm>
#include <cmath>

namespace dfcov::ctrl {

namespace {
// e^340 squared stays below DBL_MAX (≈ e^709): the product (1 + e1)(1 + e2) of the
// field-of-view kernel cannot overflow while every |u| ≤ 340.
constexpr double kMaxSeparableExponent = 340.0;

CellWindow intersect(const CellWindow& a, const CellWindow& b) {
  CellWindow w;
  w.col_begin = std::max(a.col_begin, b.col_begin);
  w.col_end = std::min(a.col_end, b.col_end);
  w.row_begin = std::max(a.row_begin, b.row_begin);
  w.row_end = std::min(a.row_end, b.row_end);
  if (w.empty()) return CellWindow{};
  return w;
}

bool within_capacity(const CellWindow& cells) {
  return cells.col_end - cells.col_begin <= kMaxWindowSideCells && cells.row_end - cells.row_begin <= kMaxWindowSideCells;
}

// The index in [0, n) nearest to −first/h (n > 0), without a library call: x = −first/h + ½ is
// compared with the bounds first (NaN included: an ADF whose 1/σ² overflows gives NaN offsets),
// so the conversion is defined, and for x > 0 truncating it is rounding to nearest.
std::int32_t nearest_index(double first, double h, std::int32_t n) {
  const double x = -first / h + 0.5;
  if (!(x > 0.0)) return 0;
  if (x >= n - 1) return n - 1;
  return static_cast<std::int32_t>(x);
}

// out[i] = scale·e^(−½·a·x_i²), x_i = first + i·h, for i in [0, n): four exps, not n. From the index
// nearest the peak the ratio of neighbouring values is geometric (ratio e^(−a·h²)) in both
// directions, so every value is a product of at most n/2 factors (relative error ≈ n·ulp).
void gaussian_table(double first, double h, double a, double scale, std::int32_t n, double* out) {
  if (n <= 0) return;
  const std::int32_t peak = nearest_index(first, h, n);
  const double x_peak = first + peak * h;
  out[peak] = scale * std::exp(-0.5 * a * x_peak * x_peak);
  const double up = std::exp(-0.5 * a * (2.0 * x_peak * h + h * h));
  const double down = std::exp(-0.5 * a * (-2.0 * x_peak * h + h * h));
  const double k = std::exp(-a * h * h);
  double ratio = up;
  for (std::int32_t i = peak + 1; i < n; ++i) {
    out[i] = out[i - 1] * ratio;
    ratio *= k;
  }
  ratio = down;
  for (std::int32_t i = peak - 1; i >= 0; --i) {
    out[i] = out[i + 1] * ratio;
    ratio *= k;
  }
}

// out[i] = e^(−rate·x_i), x_i = first + i·h: geometric, built outwards from the index nearest 0.
void exponential_table(double first, double h, double rate, std::int32_t n, double* out) {
  if (n <= 0) return;
  const std::int32_t centre = nearest_index(first, h, n);
  out[centre] = std::exp(-rate * (first + centre * h));
  const double up = std::exp(-rate * h);
  const double down = 1.0 / up;
  for (std::int32_t i = centre + 1; i < n; ++i) out[i] = out[i - 1] * up;
  for (std::int32_t i = centre - 1; i >= 0; --i) out[i] = out[i + 1] * down;
}

// Numerically safe logistic and its complement for any argument.
double logistic(double u) {
  if (u >= 0.0) return 1.0 / (1.0 + std::exp(-u));
  const double e = std::exp(u);
  return e / (1.0 + e);
}
}  // namespace

CellWindow AdfRaster::cells_of(const PreparedAdf& adf, const GridSpec& grid, const CellWindow& region) {
  const CellWindow cells = intersect(grid.window_of(adf.window), region);
  return within_capacity(cells) ? cells : CellWindow{};
}

AdfRaster::AdfRaster(const PreparedAdf& adf, const GridSpec& grid, const CellWindow& region)
    : adf_(adf), grid_(grid) {
  cells_ = intersect(grid.window_of(adf.window), region);
  if (!within_capacity(cells_)) {
    fits_ = false;
    cells_ = CellWindow{};
    return;
  }
  const std::int32_t n = width();
  for (std::int32_t i = 0; i < n; ++i) {
    dx_[static_cast<std::size_t>(i)] = grid.cell_centre(cells_.col_begin + i, 0).x() - adf.pose.x_m;
  }
  // dx rises along the row: its largest magnitude is at one end.
  const double max_dx = n > 0 ? std::max(std::fabs(dx_[0]), std::fabs(dx_[static_cast<std::size_t>(n - 1)])) : 0.0;
  const double max_dy = std::max(std::fabs(dy(cells_.row_begin)), std::fabs(dy(cells_.row_end - 1)));
  const double c = adf.cos_theta;
  const double s = adf.sin_theta;
  switch (adf.params.kind) {
    case AdfKind::gaussian:
      quad_a_ = c * c * adf.inv_sigma_x2 + s * s * adf.inv_sigma_y2;
      quad_b_ = c * s * (adf.inv_sigma_x2 - adf.inv_sigma_y2);
      quad_c_ = s * s * adf.inv_sigma_x2 + c * c * adf.inv_sigma_y2;
      break;
    case AdfKind::field_of_view: {
      quad_a_ = adf.inv_sigma_x2;
      quad_c_ = adf.inv_sigma_x2;
      const double k = adf.params.fov_slope_per_m;
      const double ch = adf.cos_half_fov;
      const double sh = adf.sin_half_fov;
      // u1 = k(r1·cos(φ/2) + r2·sin(φ/2)), u2 = k(−r1·cos(φ/2) + r2·sin(φ/2)) with
      // r1 = dx·s − dy·c (to the right) and r2 = dx·c + dy·s (ahead).
      const double alpha1 = k * (s * ch + c * sh);
      const double alpha2 = k * (-s * ch + c * sh);
      beta1_ = k * (-c * ch + s * sh);
      beta2_ = k * (c * ch + s * sh);
      direct_ = std::fabs(alpha1) * max_dx + std::fabs(beta1_) * max_dy > kMaxSeparableExponent ||
                std::fabs(alpha2) * max_dx + std::fabs(beta2_) * max_dy > kMaxSeparableExponent;
      if (!direct_ && n > 0) {
        const std::int32_t m = cells_.row_end - cells_.row_begin;
        exponential_table(dx_[0], grid.cell_m, alpha1, n, x1_.data());
        exponential_table(dx_[0], grid.cell_m, alpha2, n, x2_.data());
        exponential_table(dy(cells_.row_begin), grid.cell_m, beta1_, m, y1_.data());
        exponential_table(dy(cells_.row_begin), grid.cell_m, beta2_, m, y2_.data());
      }
      break;
    }
    case AdfKind::polynomial:
      return;
  }
  if (quad_b_ == 0.0 && n > 0) {
    gaussian_table(dx_[0], grid.cell_m, quad_a_, 1.0, n, gx_.data());
    gaussian_table(dy(cells_.row_begin), grid.cell_m, quad_c_, adf.params.amplitude, cells_.row_end - cells_.row_begin,
                   gy_.data());
  }
}

double AdfRaster::dy(std::int32_t row) const { return grid_.cell_centre(0, row).y() - adf_.pose.y_m; }

void AdfRaster::values(std::int32_t row, double* out) const { evaluate_row<false>(row, out, RowFactors{}); }

void AdfRaster::values_and_factors(std::int32_t row, double* out, RowFactors factors) const {
  evaluate_row<true>(row, out, factors);
}

void AdfRaster::add_row(std::int32_t row, double gain, double* out) const {
  const std::int32_t n = width();
  if (!direct_ && adf_.params.kind == AdfKind::gaussian && quad_b_ == 0.0) {
    // The separable case straight into the buffer, with no row in between.
    const double gy = gy_[static_cast<std::size_t>(row - cells_.row_begin)];
    for (std::int32_t i = 0; i < n; ++i) out[i] += gain * (gy * gx_[static_cast<std::size_t>(i)]);
    return;
  }
  if (!direct_ && adf_.params.kind == AdfKind::field_of_view) {
    fov_row<false, true>(row, out, RowFactors{}, gain);  // every other agent's sample, each tick
    return;
  }
  std::array<double, kMaxWindowSideCells> row_values;  // written before read
  evaluate_row<false>(row, row_values.data(), RowFactors{});
  for (std::int32_t i = 0; i < n; ++i) out[i] += gain * row_values[static_cast<std::size_t>(i)];
}

template <bool kFactors>
void AdfRaster::evaluate_row(std::int32_t row, double* out, RowFactors factors) const {
  const double y = dy(row);
  const std::int32_t n = width();
  if (direct_ || adf_.params.kind == AdfKind::polynomial) {
    direct_row<kFactors>(y, out, factors);
    return;
  }
  if (adf_.params.kind == AdfKind::field_of_view) {
    fov_row<kFactors, false>(row, out, factors, 0.0);
    return;
  }
  if (quad_b_ != 0.0) {
    anisotropic_row(y, out);
    return;
  }
  const double gy = gy_[static_cast<std::size_t>(row - cells_.row_begin)];
  for (std::int32_t i = 0; i < n; ++i) out[i] = gy * gx_[static_cast<std::size_t>(i)];
}

void AdfRaster::anisotropic_row(double y, double* out) const {
  // Q(x) = a·x² + 2b·x·y + c·y² along the row. Between neighbouring columns (spacing h) the
  // ratio of e^(−Q/2) is itself geometric with ratio K = e^(−a·h²), in both directions.
  const std::int32_t n = width();
  const double h = grid_.cell_m;
  const double a = quad_a_;
  const double b = quad_b_;
  const auto q = [&](double x) { return a * x * x + 2.0 * b * x * y + quad_c_ * y * y; };
  const double peak_x = -b * y / a;
  const double first_dx = dx_[0];
  const std::int32_t peak = nearest_index(first_dx - peak_x, h, n);
  const double k = std::exp(-a * h * h);
  const double x_peak = dx_[static_cast<std::size_t>(peak)];
  out[peak] = adf_.params.amplitude * std::exp(-0.5 * q(x_peak));
  double ratio = std::exp(-0.5 * (a * (2.0 * x_peak * h + h * h) + 2.0 * b * h * y));
  for (std::int32_t i = peak + 1; i < n; ++i) {
    out[i] = out[i - 1] * ratio;
    ratio *= k;
  }
  ratio = std::exp(-0.5 * (a * (-2.0 * x_peak * h + h * h) - 2.0 * b * h * y));
  for (std::int32_t i = peak - 1; i >= 0; --i) {
    out[i] = out[i + 1] * ratio;
    ratio *= k;
  }
}

template <bool kFactors, bool kAdd>
void AdfRaster::fov_row(std::int32_t row, double* out, RowFactors factors, double gain) const {
  const std::int32_t n = width();
  const auto r = static_cast<std::size_t>(row - cells_.row_begin);
  const double gy = gy_[r];
  const double y1 = y1_[r];
  const double y2 = y2_[r];
  for (std::int32_t i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const double e1 = x1_[u] * y1;  // e^(−u1)
    const double e2 = x2_[u] * y2;
    const double inverse = 1.0 / ((1.0 + e1) * (1.0 + e2));
    const double value = gy * gx_[u] * inverse;
    if constexpr (kAdd) {
      out[i] += gain * value;
    } else {
      out[i] = value;
    }
    if constexpr (kFactors) {
      factors.f1[i] = e1 * (1.0 + e2) * inverse;  // 1 − s1 = e1/(1 + e1)
      factors.f2[i] = e2 * (1.0 + e1) * inverse;
    }
  }
}

template <bool kFactors>
void AdfRaster::direct_row(double y, double* out, RowFactors factors) const {
  const std::int32_t n = width();
  const double amplitude = adf_.params.amplitude;
  if (adf_.params.kind == AdfKind::polynomial) {
    const double rho2 = adf_.params.radius_m * adf_.params.radius_m;
    const double scale = amplitude / (rho2 * rho2);
    for (std::int32_t i = 0; i < n; ++i) {
      const double x = dx_[static_cast<std::size_t>(i)];
      const double gap = std::min(0.0, x * x + y * y - rho2);
      out[i] = scale * gap * gap;
      if constexpr (kFactors) factors.f1[i] = -4.0 * scale * gap;
    }
    return;
  }
  // Field of view whose borders are too steep for the separable form.
  const double k = adf_.params.fov_slope_per_m;
  const double c = adf_.cos_theta;
  const double s = adf_.sin_theta;
  const double ch = adf_.cos_half_fov;
  const double sh = adf_.sin_half_fov;
  for (std::int32_t i = 0; i < n; ++i) {
    const double x = dx_[static_cast<std::size_t>(i)];
    const double r1 = x * s - y * c;
    const double r2 = x * c + y * s;
    const double u1 = k * (r1 * ch + r2 * sh);
    const double u2 = k * (-r1 * ch + r2 * sh);
    const double g = amplitude * std::exp(-0.5 * quad_a_ * (x * x + y * y));
    out[i] = g * logistic(u1) * logistic(u2);
    if constexpr (kFactors) {
      factors.f1[i] = logistic(-u1);
      factors.f2[i] = logistic(-u2);
    }
  }
}

bool add_adf(const AdfRaster& raster, double gain, const CellBuffer& buffer) {
  if (!raster.fits()) return false;
  if (raster.empty()) return true;
  const CellWindow& w = raster.cells();
  for (std::int32_t row = w.row_begin; row < w.row_end; ++row) raster.add_row(row, gain, buffer.at(w.col_begin, row));
  return true;
}

}  // namespace dfcov::ctrl
