#include "dfcov/controller/decide/coverage_term.hpp"

#include <array>

#include "dfcov/common/fixed_vector.hpp"
#include "dfcov/common/grid.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/task/penalty_kernel.hpp"
#include "dfcov/controller/task/task_field.hpp"

namespace dfcov::ctrl {

namespace {

// Σ over the window of h = σ·∂f/∂d·(own value) times 1, dx, dy, dx², dx·dy, dy², and for the
// field of view the same first moments of h·(1 − s1) and h·(1 − s2); polynomial: of h·f1/d.
struct Moments {
  double x = 0.0, y = 0.0, xx = 0.0, xy = 0.0, yy = 0.0;
  double n1 = 0.0, n1x = 0.0, n1y = 0.0;
  double n2 = 0.0, n2x = 0.0, n2y = 0.0;
};

struct RowBuffers {
  std::array<double, kMaxWindowSideCells> f1;  // written before read
  std::array<double, kMaxWindowSideCells> f2;  // written before read
};

// One row of the window, whose own values v are already in the work area: returns Σσf and the
// row's moments. kKind fixes which moments the ADF's gradient needs (gradient_from), so each
// specialisation is one straight loop the compiler vectorises.
struct RowSums {
  double xi = 0.0, r0 = 0.0, rx = 0.0, rxx = 0.0, r1 = 0.0, r1x = 0.0, r2 = 0.0, r2x = 0.0;
};

// Which moments a row must give: an isotropic Gaussian's gradient has no turning part
// (κ = 0 in gradient_from), so it needs no dx² moment.
enum class RowKind : std::uint8_t { gaussian_isotropic, gaussian, field_of_view, polynomial };

template <RowKind kKind, bool kUnitWeights, typename Penalty>
RowSums row_sums(const Penalty& penalty, std::int32_t n, const double* v, const double* f1, const double* f2,
                 const double* dx, const double* desired, const double* weight, const double* others) {
  RowSums r;
  for (std::int32_t i = 0; i < n; ++i) {
    const double d = others[i] + v[i];
    const double w = kUnitWeights ? 1.0 : weight[i];
    r.xi += w * penalty.cost(desired[i], d);
    // The polynomial's gradient factor is its own row (f1); the Gaussians' is the value.
    const double h = w * penalty.slope(desired[i], d) * (kKind == RowKind::polynomial ? f1[i] : v[i]);
    r.r0 += h;
    r.rx += h * dx[i];
    if constexpr (kKind == RowKind::gaussian) r.rxx += h * dx[i] * dx[i];
    if constexpr (kKind == RowKind::field_of_view) {
      r.r1 += h * f1[i];
      r.r1x += h * f1[i] * dx[i];
      r.r2 += h * f2[i];
      r.r2x += h * f2[i] * dx[i];
    }
  }
  return r;
}

template <bool kUnitWeights, typename Penalty>
double window_pass(const Penalty& penalty, WorkArea& work, const AdfRaster& raster, Moments& m) {
  RowBuffers rows;
  const CellWindow& w = raster.cells();
  const std::int32_t n = raster.width();
  const double* dx = raster.dx_table();
  const PreparedAdf& adf = raster.adf();
  const bool isotropic = adf.params.kind == AdfKind::gaussian && adf.inv_sigma_x2 == adf.inv_sigma_y2;
  const RowKind kind = isotropic                                     ? RowKind::gaussian_isotropic
                       : adf.params.kind == AdfKind::gaussian        ? RowKind::gaussian
                       : adf.params.kind == AdfKind::field_of_view ? RowKind::field_of_view
                                                                     : RowKind::polynomial;
  double xi = 0.0;
  for (std::int32_t row = w.row_begin; row < w.row_end; ++row) {
    double* f1 = rows.f1.data();
    double* f2 = rows.f2.data();
    const std::size_t at = work.offset(w.col_begin, row);
    // The own values go straight into the work area, where the descent check reads them.
    double* v = work.own_now() + at;
    raster.values_and_factors(row, v, RowFactors{f1, f2});
    const double* desired = work.desired() + at;
    const double* weight = work.weight() + at;
    const double* others = work.others() + at;
    RowSums r;
    switch (kind) {
      case RowKind::field_of_view:
        r = row_sums<RowKind::field_of_view, kUnitWeights>(penalty, n, v, f1, f2, dx, desired, weight, others);
        break;
      case RowKind::polynomial:
        r = row_sums<RowKind::polynomial, kUnitWeights>(penalty, n, v, f1, f2, dx, desired, weight, others);
        break;
      case RowKind::gaussian:
        r = row_sums<RowKind::gaussian, kUnitWeights>(penalty, n, v, f1, f2, dx, desired, weight, others);
        break;
      case RowKind::gaussian_isotropic:
        r = row_sums<RowKind::gaussian_isotropic, kUnitWeights>(penalty, n, v, f1, f2, dx, desired, weight, others);
        break;
    }
    const double dy = raster.dy(row);
    xi += r.xi;
    m.x += r.rx;
    m.y += dy * r.r0;
    m.xx += r.rxx;
    m.xy += dy * r.rx;
    m.yy += dy * dy * r.r0;
    m.n1 += r.r1;
    m.n1x += r.r1x;
    m.n1y += dy * r.r1;
    m.n2 += r.r2;
    m.n2x += r.r2x;
    m.n2y += dy * r.r2;
  }
  return xi;
}

// ∂ξ/∂p from the moments (docs/framework.md §4.3 gives each ADF's gradient in this form).
Vec3 gradient_from(const PreparedAdf& adf, const Moments& m) {
  const double c = adf.cos_theta;
  const double s = adf.sin_theta;
  switch (adf.params.kind) {
    case AdfKind::gaussian: {
      // ∂d/∂x = d(a·dx + b·dy), ∂d/∂y = d(b·dx + c·dy), ∂d/∂θ = d·κ·(−cs·dx² + (c² − s²)·dx·dy + cs·dy²).
      const double a = c * c * adf.inv_sigma_x2 + s * s * adf.inv_sigma_y2;
      const double b = c * s * (adf.inv_sigma_x2 - adf.inv_sigma_y2);
      const double cc = s * s * adf.inv_sigma_x2 + c * c * adf.inv_sigma_y2;
      const double kappa = adf.inv_sigma_y2 - adf.inv_sigma_x2;
      return Vec3(a * m.x + b * m.y, b * m.x + cc * m.y,
                  kappa * (-c * s * m.xx + (c * c - s * s) * m.xy + c * s * m.yy));
    }
    case AdfKind::field_of_view: {
      const double k = adf.params.fov_slope_per_m;
      const double ch = adf.cos_half_fov;
      const double sh = adf.sin_half_fov;
      const double alpha1 = k * (s * ch + c * sh);
      const double beta1 = k * (-c * ch + s * sh);
      const double alpha2 = k * (-s * ch + c * sh);
      const double beta2 = k * (c * ch + s * sh);
      // ∂u1/∂θ = k(cos(φ/2)·r2 − sin(φ/2)·r1), ∂u2/∂θ = k(−cos(φ/2)·r2 − sin(φ/2)·r1).
      const double p1x = ch * c - sh * s;
      const double p1y = ch * s + sh * c;
      const double p2x = -(ch * c + sh * s);
      const double p2y = sh * c - ch * s;
      const double g = adf.inv_sigma_x2;
      return Vec3(g * m.x - alpha1 * m.n1 - alpha2 * m.n2, g * m.y - beta1 * m.n1 - beta2 * m.n2,
                  k * (p1x * m.n1x + p1y * m.n1y + p2x * m.n2x + p2y * m.n2y));
    }
    case AdfKind::polynomial:
      return Vec3(m.x, m.y, 0.0);
  }
  return Vec3::Zero();
}

}  // namespace

CoverageTerm coverage_term(WorkArea& work, const CostParams& cost, const PreparedAdf& own) {
  CoverageTerm term;
  term.neighbours_overlapping = work.neighbours_overlapping();
  const AdfRaster raster(own, work.grid(), work.block());
  Moments m;
  const bool unit = work.unit_weights();
  const double xi = dispatch_penalty(cost, [&](const auto& penalty) {
    return unit ? window_pass<true>(penalty, work, raster, m) : window_pass<false>(penalty, work, raster, m);
  });
  if (raster.fits()) work.note_own_values(PlacedAdf{own.params, own.pose}, raster.cells());
  const double area = work.grid().cell_area_m2();
  term.cells = raster.cells().cell_count();
  term.xi_local = xi * area;
  term.gradient = gradient_from(own, m) * area;
  return term;
}

CoverageTerm coverage_term(const TaskField& task, const CostParams& cost, Span<const float> weights,
                           const PlacedAdf& own, Span<const PlacedAdf> neighbours, WorkArea& work) {
  FixedVector<CoveringNeighbour, kMaxNeighbours> covering;
  for (const PlacedAdf& n : neighbours) (void)covering.push_back(CoveringNeighbour{n, 0.0, 0.0});
  if (!is_ok(work.prepare(task, weights, own, 0.0, covering.view()))) return CoverageTerm{};
  return coverage_term(work, cost, prepare_adf(own.params, own.pose));
}

}  // namespace dfcov::ctrl
