#include "dfcov/controller/decide/descent_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "dfcov/controller/adf/adf_distance_bound.hpp"
#include "dfcov/controller/adf/adf_raster.hpp"
#include "dfcov/controller/decide/work_area.hpp"
#include "dfcov/controller/task/penalty_kernel.hpp"

namespace dfcov::ctrl {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// refined_interaction corrects the cells whose own change is above this share of the step's
// largest possible change at a cell.
constexpr double kCorrectedShare = 0.1;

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

// σ·(f(next) − f(now)) at one cell, where `base` is what the others give it.
template <typename Penalty>
inline double cell_change(const Penalty& penalty, double w, double desired, double base, double now, double nx) {
  return w * (penalty.cost(desired, base + nx) - penalty.cost(desired, base + now));
}

// Σ_c σ·(f(next) − f(now)) over columns [0, n) of one row, added to `own`.
template <bool kUnitWeights, typename Penalty>
void own_change(const Penalty& penalty, std::int32_t n, const double* desired, const double* weight,
                const double* others, const double* now, const double* nx, double& own) {
  double sum = 0.0;
  for (std::int32_t i = 0; i < n; ++i) {
    const double w = kUnitWeights ? 1.0 : weight[i];
    sum += cell_change(penalty, w, desired[i], others[i], now[i], nx[i]);
  }
  own += sum;
}

// The same, and Σ_c σ·L·n·δ_i² over cells that `count` neighbours can change by `bound`
// together, added to `charge`.
template <bool kUnitWeights, typename Penalty>
void charged_change(const Penalty& penalty, std::int32_t n, const double* desired, const double* weight,
                    const double* others, const double* now, const double* nx, double bound, double count,
                    double& own, double& charge) {
  double own_sum = 0.0;
  double charge_sum = 0.0;
  for (std::int32_t i = 0; i < n; ++i) {
    const double w = kUnitWeights ? 1.0 : weight[i];
    const double base = others[i];
    const double delta = std::fabs(nx[i] - now[i]);
    own_sum += cell_change(penalty, w, desired[i], base, now[i], nx[i]);
    charge_sum += w * penalty.curvature(desired[i], base + now[i], delta + bound) * delta * delta;
  }
  own += own_sum;
  charge += count * charge_sum;
}

// The moved ADF's values along `row` over the columns of `span`, 0 around its window.
void moved_row(const AdfRaster& next, const CellWindow& span, std::int32_t row, double* out) {
  const std::int32_t width = span.col_end - span.col_begin;
  const std::int32_t lead = next.cells().col_begin - span.col_begin;
  const bool inside = !next.empty() && row >= next.cells().row_begin && row < next.cells().row_end;
  const std::int32_t values_begin = inside ? lead : width;
  const std::int32_t values_end = inside ? lead + next.width() : width;
  for (std::int32_t i = 0; i < values_begin; ++i) out[i] = 0.0;
  for (std::int32_t i = values_end; i < width; ++i) out[i] = 0.0;
  if (inside) next.values(row, out + lead);
}

// The work area's buffers along `row`, from the first column of `span`.
struct WorkRow {
  const double* desired;
  const double* weight;
  const double* others;
  const double* now;  // the own ADF at the current pose
};
WorkRow work_row(WorkArea& work, const CellWindow& span, std::int32_t row) {
  const std::size_t at = work.offset(span.col_begin, row);
  return WorkRow{work.desired() + at, work.weight() + at, work.others() + at, work.own_now() + at};
}

// kCharged: some covering neighbour can act in the work area (otherwise there is no cross term
// and no bound segments are built). kUnitWeights: σ = 1 on every cell. The neighbours' bound
// is constant along a row between the edges of their reach windows, so each row is walked a
// segment at a time, with the bound and the count as constants, and cells no neighbour can
// change pay no charge at all.
template <bool kCharged, bool kUnitWeights, typename Penalty>
CellChange coverage_change(const Penalty& penalty, WorkArea& work, const AdfRaster& next, const CellWindow& now_cells) {
  const CellWindow span = hull(now_cells, next.cells());
  std::array<double, kMaxWindowSideCells> next_row;  // written before read
  const std::int32_t width = span.col_end - span.col_begin;
  double own = 0.0;
  double charge = 0.0;
  for (std::int32_t row = span.row_begin; row < span.row_end; ++row) {
    moved_row(next, span, row, next_row.data());
    const WorkRow r = work_row(work, span, row);
    const double* desired = r.desired;
    const double* weight = r.weight;
    const double* others = r.others;
    const double* now = r.now;
    const double* nx = next_row.data();
    if constexpr (kCharged) {
      for (const BoundSegment& seg : work.row_segments(row)) {
        const std::int32_t begin = std::max(seg.col_begin, span.col_begin);
        const std::int32_t end = std::min(seg.col_end, span.col_end);
        if (begin >= end) continue;
        const std::int32_t i = begin - span.col_begin;
        const std::int32_t n = end - begin;
        if (seg.count == 0.0) {
          own_change<kUnitWeights>(penalty, n, desired + i, weight + i, others + i, now + i, nx + i, own);
        } else {
          charged_change<kUnitWeights>(penalty, n, desired + i, weight + i, others + i, now + i, nx + i, seg.bound,
                                       seg.count, own, charge);
        }
      }
    } else {
      own_change<kUnitWeights>(penalty, width, desired, weight, others, now, nx, own);
    }
  }
  CellChange out;
  out.own = own;
  // |δ_i||δ_j| ≤ ½(δ_i² + δ_j²): each agent of a pair charges its own half, for every neighbour
  // that can change the cell at all. (Weighting the halves by the ratio of the two agents'
  // bounds b_j/b_i is sound too, and loses against this on the thesis teams: docs/benchmarks.md.)
  out.charge = 0.5 * charge;
  return out;
}

// The refined charge (refined_interaction). At a cell that `count` neighbours can reach and
// the own step changes by a = δ_i, the pair shares Σ_j ½L·[a² − max(0, a − b_j(c))²], with L
// over the coverages Σ_j b_j(c) allows. Σ_j b_j(c) is taken from the cell's square of
// WorkArea::block_bound (an upper bound, like the segment's); the corrections max(0, a − b_j)²
// need each neighbour's own bound at the cell, so they are taken only where a > `correct_from`:
// leaving one out only makes the charge larger.
template <bool kUnitWeights, typename Penalty>
double refined_charge(const Penalty& penalty, WorkArea& work, const AdfRaster& next, const CellWindow& now_cells,
                      double correct_from) {
  const CellWindow span = hull(now_cells, next.cells());
  const GridSpec& grid = work.grid();
  const std::size_t n_reach = work.neighbours_in_reach();
  constexpr std::int32_t kSquare = WorkArea::kBoundBlockCells;
  std::array<double, kMaxWindowSideCells> next_row;  // written before read
  double charge = 0.0;
  for (std::int32_t row = span.row_begin; row < span.row_end; ++row) {
    moved_row(next, span, row, next_row.data());
    const WorkRow r = work_row(work, span, row);
    const double* nx = next_row.data();
    const double y = grid.cell_centre(0, row).y();
    for (const BoundSegment& seg : work.row_segments(row)) {
      if (seg.count == 0.0) continue;
      const std::int32_t seg_begin = std::max(seg.col_begin, span.col_begin);
      const std::int32_t seg_end = std::min(seg.col_end, span.col_end);
      // count·a² with L over a + Σ_j b_j, a stretch at a time over which the square (and so
      // the bound) is one.
      double share_sum = 0.0;
      for (std::int32_t begin = seg_begin; begin < seg_end;) {
        const std::int32_t square_end = work.block().col_begin + ((begin - work.block().col_begin) / kSquare + 1) * kSquare;
        const std::int32_t end = std::min(seg_end, square_end);
        const double extra = std::min(seg.bound, work.block_bound(begin, row));
        for (std::int32_t col = begin; col < end; ++col) {
          const auto i = static_cast<std::size_t>(col - span.col_begin);
          const double w = kUnitWeights ? 1.0 : r.weight[i];
          const double a = std::fabs(nx[i] - r.now[i]);
          share_sum += w * penalty.curvature(r.desired[i], r.others[i] + r.now[i], a + extra) * a * a;
        }
        begin = end;
      }
      charge += seg.count * share_sum;
      // The corrections, where the own change is large enough for them to matter.
      for (std::int32_t col = seg_begin; col < seg_end; ++col) {
        const auto i = static_cast<std::size_t>(col - span.col_begin);
        const double a = std::fabs(nx[i] - r.now[i]);
        if (!(a > correct_from)) continue;
        const double x = grid.cell_centre(col, 0).x();
        double taken = 0.0;
        for (std::size_t j = 0; j < n_reach; ++j) {
          const CellWindow& w = work.reach_cells(j);
          if (row < w.row_begin || row >= w.row_end || col < w.col_begin || col >= w.col_end) continue;
          const Vec2 centre = work.reach_centre(j);
          const double over = a - work.distance_bound(j).at(x - centre.x(), y - centre.y());
          if (over > 0.0) taken += over * over;
        }
        if (taken == 0.0) continue;
        const double w = kUnitWeights ? 1.0 : r.weight[i];
        const double extra = std::min(seg.bound, work.block_bound(col, row));
        charge -= w * penalty.curvature(r.desired[i], r.others[i] + r.now[i], a + extra) * taken;
      }
    }
  }
  return 0.5 * charge;
}

}  // namespace

double refined_interaction(WorkArea& work, const CostParams& cost, const AdfParams& own, const Pose& now,
                           const Pose& next, double coverage_gain) {
  if (work.neighbours_in_reach() == 0) return 0.0;
  work.prepare_refinement();
  const CellWindow now_cells = AdfRaster::cells_of(prepare_adf(own, now), work.grid(), work.block());
  const AdfRaster next_raster(prepare_adf(own, next), work.grid(), work.block());
  // The corrections are worth their cost where the own change is more than a small share of
  // the most this step can change any cell.
  const double step_m = (next.position() - now.position()).norm();
  const double turn_rad = std::fabs(wrap_angle_rad(next.theta_rad - now.theta_rad));
  const double correct_from = kCorrectedShare * adf_period_bound(own, step_m, turn_rad);
  const double charge = dispatch_penalty(cost, [&](const auto& penalty) {
    return work.unit_weights() ? refined_charge<true>(penalty, work, next_raster, now_cells, correct_from)
                               : refined_charge<false>(penalty, work, next_raster, now_cells, correct_from);
  });
  return coverage_gain * charge * work.grid().cell_area_m2();
}

PotentialChange potential_change(WorkArea& work, const CostParams& cost, const AdfParams& own, const Pose& now,
                                 const Pose& next, Span<const Vec2> bodies, const DescentParams& params) {
  const GridSpec& grid = work.grid();
  const CellWindow now_cells = AdfRaster::cells_of(prepare_adf(own, now), grid, work.block());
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
