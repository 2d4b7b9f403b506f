#include "dfcov/controller/decide/descent_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "dfcov/controller/adf/adf_raster.hpp"
#include "dfcov/controller/decide/work_area.hpp"
#include "dfcov/controller/task/penalty_kernel.hpp"

namespace dfcov::ctrl {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

CellWindow hull(const CellWindow& a, const CellWindow& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return CellWindow{std::min(a.col_begin, b.col_begin), std::max(a.col_end, b.col_end),
                    std::min(a.row_begin, b.row_begin), std::max(a.row_end, b.row_end)};
}

struct CellChange {
  double own = 0.0;     // Σ σ·(f(next) − f(now))
  double charge = 0.0;  // ½ Σ σ·L·n·δ_i²
};

// kCharged: some covering neighbour can act in the work area (otherwise there is no cross term
// and the neighbour bounds are not even built). kUnitWeights: σ = 1 on every cell.
template <bool kCharged, bool kUnitWeights, typename Penalty>
CellChange coverage_change(const Penalty& penalty, WorkArea& work, const AdfRaster& next, const CellWindow& now_cells) {
  const CellWindow span = hull(now_cells, next.cells());
  const double* bound = kCharged ? work.neighbour_bound() : nullptr;
  std::array<double, kMaxWindowSideCells> next_row;  // written before read
  const std::int32_t width = span.col_end - span.col_begin;
  const std::int32_t lead = next.cells().col_begin - span.col_begin;
  CellChange out;
  double own = 0.0;
  double charge = 0.0;
  for (std::int32_t row = span.row_begin; row < span.row_end; ++row) {
    for (std::int32_t i = 0; i < width; ++i) next_row[static_cast<std::size_t>(i)] = 0.0;
    const bool next_row_inside = !next.empty() && row >= next.cells().row_begin && row < next.cells().row_end;
    if (next_row_inside) next.values(row, next_row.data() + lead);
    const std::size_t at = work.offset(span.col_begin, row);
    const double* desired = work.desired() + at;
    const double* weight = work.weight() + at;
    const double* others = work.others() + at;
    const double* now = work.own_now() + at;
    const double* nx = next_row.data();
    if constexpr (kCharged) {
      const double* b = bound + at;
      const double* count = work.neighbour_count() + at;
      for (std::int32_t i = 0; i < width; ++i) {
        const double w = kUnitWeights ? 1.0 : weight[i];
        const double base = others[i];
        const double delta = std::fabs(nx[i] - now[i]);
        own += w * (penalty.cost(desired[i], base + nx[i]) - penalty.cost(desired[i], base + now[i]));
        charge += w * penalty.curvature(desired[i], base + now[i], delta + b[i]) * delta * delta * count[i];
      }
    } else {
      for (std::int32_t i = 0; i < width; ++i) {
        const double w = kUnitWeights ? 1.0 : weight[i];
        const double base = others[i];
        own += w * (penalty.cost(desired[i], base + nx[i]) - penalty.cost(desired[i], base + now[i]));
      }
    }
  }
  out.own = own;
  // |δ_i||δ_j| ≤ ½(δ_i² + δ_j²): each agent of a pair charges its own half, for every neighbour
  // that can change the cell at all. (Weighting the halves by the ratio of the two agents'
  // bounds b_j/b_i is sound too, and loses against this on the thesis teams: docs/benchmarks.md.)
  out.charge = 0.5 * charge;
  return out;
}

}  // namespace

PotentialChange potential_change(WorkArea& work, const CostParams& cost, const AdfParams& own, const Pose& now,
                                 const Pose& next, Span<const Vec2> bodies, const DescentParams& params) {
  const GridSpec& grid = work.grid();
  const CellWindow now_cells = AdfRaster(prepare_adf(own, now), grid, work.block()).cells();
  const AdfRaster next_raster(prepare_adf(own, next), grid, work.block());
  const bool charged = work.neighbours_in_reach() > 0;
  const bool unit = work.unit_weights();
  const CellChange xi = dispatch_penalty(cost, [&](const auto& penalty) {
    if (charged) {
      return unit ? coverage_change<true, true>(penalty, work, next_raster, now_cells)
                  : coverage_change<true, false>(penalty, work, next_raster, now_cells);
    }
    return unit ? coverage_change<false, true>(penalty, work, next_raster, now_cells)
                : coverage_change<false, false>(penalty, work, next_raster, now_cells);
  });

  // The barrier, pair by pair (docs/framework.md §9.2). After the step the pair is at least
  // ρ − x_i − x_j apart, x the signed approaches along the line between them, and the pair's
  // 2·l is convex and decreasing in the distance, so its change is at most
  // ½[2l(ρ − 2x_i) − 2l(ρ)] + ½[2l(ρ − 2x_j) − 2l(ρ)]: each agent accounts for its own half,
  // whatever the other does. A body that does not move (x_j = 0) is covered by the same half.
  const CollisionRadii& radii = params.radii;
  const Vec2 step = next.position() - now.position();
  double v_change = 0.0;
  bool escaping = false;
  for (const Vec2& body : bodies) {
    const Vec2 offset = body - now.position();
    const double rho_now = offset.norm();
    if (rho_now == 0.0) continue;
    const double approach = step.dot(offset) / rho_now;
    const double rho_bound = rho_now - 2.0 * approach;
    if (rho_now <= radii.safety_m) {
      // Inside r already (a sensing error): only moving out is allowed, and any step out is
      // accepted whatever it does to ξ — leaving a collision comes first.
      if (approach > 0.0) return PotentialChange{kInfinity, 0.0};
      escaping = true;
      continue;
    }
    if (rho_bound <= radii.safety_m) return PotentialChange{kInfinity, 0.0};
    v_change += collision_barrier(radii, rho_bound) - collision_barrier(radii, rho_now);
  }
  if (escaping) return PotentialChange{0.0, 0.0, -kInfinity};
  const double area = grid.cell_area_m2();
  PotentialChange change;
  change.own = params.coverage_gain * xi.own * area;
  change.interaction = params.coverage_gain * xi.charge * area;
  change.barrier = params.collision_gain * v_change;
  return change;
}

}  // namespace dfcov::ctrl
