#include "dfcov/controller/decide/work_area.hpp"

#include <algorithm>
#include <cmath>

#include "dfcov/controller/task/task_field.hpp"

namespace dfcov::ctrl {

namespace {
Box grown(const Box& box, double by_m) {
  return Box{box.min_x_m - by_m, box.min_y_m - by_m, box.max_x_m + by_m, box.max_y_m + by_m};
}

CellWindow clipped(const CellWindow& a, const CellWindow& b) {
  CellWindow w{std::max(a.col_begin, b.col_begin), std::min(a.col_end, b.col_end),
               std::max(a.row_begin, b.row_begin), std::min(a.row_end, b.row_end)};
  return w.empty() ? CellWindow{} : w;
}

// Most blocks hold no obstacle and no weighted cell: there σ = 1 exactly, and the unit-weight
// kernels give the same sums bit for bit (a product by 1 is exact) with less work.
bool all_one(Span<const float> weights, const GridSpec& grid, const CellWindow& block) {
  const auto width = static_cast<std::size_t>(block.col_end - block.col_begin);
  std::int32_t others = 0;
  for (std::int32_t row = block.row_begin; row < block.row_end; ++row) {
    const float* w = weights.data() + grid.index(block.col_begin, row);
    for (std::size_t i = 0; i < width; ++i) others += w[i] != 1.0f ? 1 : 0;
  }
  return others == 0;
}
}  // namespace

bool WorkArea::fits(const GridSpec& grid, const AdfParams& own, double reach_m) {
  const double half_m = adf_window(own, Pose{}).max_x_m + reach_m + grid.cell_m;
  // A span of w metres holds at most w/cell + 1 cell centres.
  return 2.0 * half_m / grid.cell_m + 1.0 <= static_cast<double>(kMaxWindowSideCells);
}

Status WorkArea::block_for(const GridSpec& grid, const AdfParams& own, const Pose& pose, double reach_m,
                           CellWindow& block) {
  // One cell of margin more than the reach: the window of the moved ADF is decided on cell
  // centres, so it may gain a cell beyond the grown box's rounding.
  block = grid.window_of(grown(adf_window(own, pose), reach_m + grid.cell_m));
  if (block.col_end - block.col_begin > kMaxWindowSideCells || block.row_end - block.row_begin > kMaxWindowSideCells) {
    return Status::capacity_exceeded;
  }
  return Status::ok;
}

Status WorkArea::prepare(const TaskField& task, Span<const float> weights, const PlacedAdf& own, double reach_m,
                         Span<const CoveringNeighbour> neighbours) {
  grid_ = task.grid();
  own_values_known_ = false;
  const Status s = block_for(grid_, own.params, own.pose, reach_m, block_);
  if (!is_ok(s)) {
    block_ = CellWindow{};
    return s;
  }
  if (neighbours.size() > kMaxNeighbours) return Status::capacity_exceeded;
  overlapping_ = 0;
  bands_ready_ = false;
  refinement_ready_ = false;
  const std::int32_t n = stride();
  const std::size_t cells = block_.cell_count();
  unit_weights_ = weights.empty() || all_one(weights, grid_, block_);
  for (std::int32_t row = block_.row_begin; row < block_.row_end; ++row) {
    const std::size_t at = offset(block_.col_begin, row);
    task.desired_row(row, block_.col_begin, n, desired_.data() + at);
    if (!unit_weights_) {
      const float* w = weights.data() + grid_.index(block_.col_begin, row);
      for (std::int32_t i = 0; i < n; ++i) weight_[at + static_cast<std::size_t>(i)] = static_cast<double>(w[i]);
    }
  }
  // coverage_term writes the own ADF over its window; only the ring of the block around it
  // must read as 0 (the trials' windows reach into it).
  const CellWindow own_cells = clipped(grid_.window_of(adf_window(own.params, own.pose)), block_);
  for (std::int32_t row = block_.row_begin; row < block_.row_end; ++row) {
    double* out = own_now_.data() + offset(block_.col_begin, row);
    const bool inside = !own_cells.empty() && row >= own_cells.row_begin && row < own_cells.row_end;
    const std::int32_t skip_begin = inside ? own_cells.col_begin - block_.col_begin : n;
    const std::int32_t skip_end = inside ? own_cells.col_end - block_.col_begin : n;
    for (std::int32_t i = 0; i < skip_begin; ++i) out[i] = 0.0;
    for (std::int32_t i = skip_end; i < n; ++i) out[i] = 0.0;
  }
  in_reach_ = 0;
  for (const CoveringNeighbour& n_j : neighbours) {
    // Its truncated ADF changes only inside its window grown by its reach (cells may enter
    // or leave the window there), by at most the Lipschitz bound plus the edge jump.
    const Box reach = grown(adf_window(n_j.adf.params, n_j.adf.pose), n_j.reach_m + grid_.cell_m);
    const CellWindow w = clipped(grid_.window_of(reach), block_);
    if (w.empty()) continue;
    reach_cells_[in_reach_] = w;
    reach_bound_[in_reach_] = adf_period_bound(n_j.adf.params, n_j.reach_m, n_j.turn_rad);
    reach_neighbour_[in_reach_] = n_j;
    ++in_reach_;
  }
  // The first overlapping neighbour is written, not added, so the block is cleared only
  // around its window; the others are added in neighbour order.
  const CellBuffer others{others_.data(), block_};
  for (const CoveringNeighbour& n_j : neighbours) {
    // Most neighbours' windows miss the block: they need no trigonometry and no tables.
    if (clipped(grid_.window_of(adf_window(n_j.adf.params, n_j.adf.pose)), block_).empty()) continue;
    const AdfRaster raster(prepare_adf(n_j.adf.params, n_j.adf.pose), grid_, block_);
    if (!raster.fits()) return Status::capacity_exceeded;
    if (raster.empty()) continue;
    if (overlapping_ == 0) {
      write_first(raster);
    } else {
      (void)add_adf(raster, 1.0, others);
    }
    ++overlapping_;
  }
  if (overlapping_ == 0) {
    for (std::size_t i = 0; i < cells; ++i) others_[i] = 0.0;
  }
  return Status::ok;
}

void WorkArea::write_first(const AdfRaster& raster) {
  const std::int32_t n = stride();
  const CellWindow& w = raster.cells();
  const std::int32_t lead = w.col_begin - block_.col_begin;
  const std::int32_t tail = lead + raster.width();
  for (std::int32_t row = block_.row_begin; row < block_.row_end; ++row) {
    double* out = others_.data() + offset(block_.col_begin, row);
    if (row < w.row_begin || row >= w.row_end) {
      for (std::int32_t i = 0; i < n; ++i) out[i] = 0.0;
      continue;
    }
    for (std::int32_t i = 0; i < lead; ++i) out[i] = 0.0;
    raster.values(row, out + lead);
    for (std::int32_t i = tail; i < n; ++i) out[i] = 0.0;
  }
}

Span<const BoundSegment> WorkArea::row_segments(std::int32_t row) {
  if (!bands_ready_) build_bands();
  const std::size_t band = band_of_row_[static_cast<std::size_t>(row - block_.row_begin)];
  return Span<const BoundSegment>(band_segments_[band].data(), band_size_[band]);
}

void WorkArea::build_bands() {
  static_assert(kMaxNeighbours <= 64, "one bit per neighbour in a row's mask");
  static_assert(kMaxBoundBands <= 256, "a band's index fits a byte");
  std::size_t n_bands = 0;
  std::uint64_t last_mask = 0;
  for (std::int32_t row = block_.row_begin; row < block_.row_end; ++row) {
    std::uint64_t mask = 0;
    for (std::size_t j = 0; j < in_reach_; ++j) {
      const CellWindow& w = reach_cells_[j];
      if (row >= w.row_begin && row < w.row_end) mask |= std::uint64_t{1} << j;
    }
    // The mask changes only at a reach window's first or last row: at most kMaxBoundBands bands.
    if (n_bands == 0 || mask != last_mask) {
      band_size_[n_bands] = bound_segments(row, block_.col_begin, block_.col_end, band_segments_[n_bands].data());
      last_mask = mask;
      ++n_bands;
    }
    band_of_row_[static_cast<std::size_t>(row - block_.row_begin)] = static_cast<std::uint8_t>(n_bands - 1);
  }
  bands_ready_ = true;
}

void WorkArea::prepare_refinement() {
  if (refinement_ready_) return;
  refinement_ready_ = true;
  // A slot per neighbour in reach: a cached bound made for the same inputs, or a new one in
  // an entry that no neighbour of this tick uses (there are as many entries as neighbours).
  std::uint64_t used = 0;
  static_assert(kMaxNeighbours <= 64, "the used-entry mask is 64 bits");
  for (std::size_t j = 0; j < in_reach_; ++j) {
    const CoveringNeighbour& n_j = reach_neighbour_[j];
    std::size_t slot = bound_cache_size_;
    for (std::size_t e = 0; e < bound_cache_size_; ++e) {
      if (bound_cache_[e].made_for(n_j.adf.params, n_j.reach_m, n_j.turn_rad, grid_.cell_m)) {
        slot = e;
        break;
      }
    }
    if (slot == bound_cache_size_) {
      if (bound_cache_size_ < kMaxNeighbours) {
        ++bound_cache_size_;
      } else {
        while ((used >> bound_cache_next_ & 1u) != 0) bound_cache_next_ = (bound_cache_next_ + 1) % kMaxNeighbours;
        slot = bound_cache_next_;
        bound_cache_next_ = (bound_cache_next_ + 1) % kMaxNeighbours;
      }
      bound_cache_[slot].set(n_j.adf.params, n_j.reach_m, n_j.turn_rad, grid_.cell_m);
    }
    used |= std::uint64_t{1} << slot;
    bound_slot_[j] = static_cast<std::uint8_t>(slot);
  }
  // Σ_j b_j over each square: each neighbour's largest bound over the square's cell centres.
  const std::int32_t side = kBoundBlockCells;
  const std::int32_t across = (block_.col_end - block_.col_begin + side - 1) / side;
  const std::int32_t down = (block_.row_end - block_.row_begin + side - 1) / side;
  blocks_across_ = static_cast<std::size_t>(across);
  for (std::size_t k = 0; k < static_cast<std::size_t>(across * down); ++k) block_bound_[k] = 0.0;
  for (std::size_t j = 0; j < in_reach_; ++j) {
    const CellWindow& w = reach_cells_[j];
    const AdfDistanceBound& bound = distance_bound(j);
    const Vec2 centre = reach_centre(j);
    for (std::int32_t by = (w.row_begin - block_.row_begin) / side; by * side + block_.row_begin < w.row_end; ++by) {
      const std::int32_t row0 = block_.row_begin + by * side;
      const std::int32_t row1 = std::min(row0 + side, block_.row_end) - 1;
      const double y0 = grid_.cell_centre(0, row0).y() - centre.y();
      const double y1 = grid_.cell_centre(0, row1).y() - centre.y();
      const double near_y = y0 > 0.0 ? y0 : (y1 < 0.0 ? -y1 : 0.0);
      const double far_y = std::max(std::fabs(y0), std::fabs(y1));
      for (std::int32_t bx = (w.col_begin - block_.col_begin) / side; bx * side + block_.col_begin < w.col_end; ++bx) {
        const std::int32_t col0 = block_.col_begin + bx * side;
        const std::int32_t col1 = std::min(col0 + side, block_.col_end) - 1;
        const double x0 = grid_.cell_centre(col0, 0).x() - centre.x();
        const double x1 = grid_.cell_centre(col1, 0).x() - centre.x();
        const double near_x = x0 > 0.0 ? x0 : (x1 < 0.0 ? -x1 : 0.0);
        const double far_x = std::max(std::fabs(x0), std::fabs(x1));
        block_bound_[static_cast<std::size_t>(by * across + bx)] +=
            bound.over(std::sqrt(near_x * near_x + near_y * near_y), std::sqrt(far_x * far_x + far_y * far_y),
                       std::max(far_x, far_y));
      }
    }
  }
}

std::size_t WorkArea::bound_segments(std::int32_t row, std::int32_t col_begin, std::int32_t col_end,
                                     BoundSegment* out) const {
  if (col_begin >= col_end) return 0;
  // The cuts: the range's ends and every edge of a reach window crossing this row inside it.
  std::array<std::int32_t, kMaxBoundSegments + 1> cuts;  // written before read
  std::size_t n_cuts = 0;
  cuts[n_cuts++] = col_begin;
  for (std::size_t j = 0; j < in_reach_; ++j) {
    const CellWindow& w = reach_cells_[j];
    if (row < w.row_begin || row >= w.row_end) continue;
    if (w.col_begin > col_begin && w.col_begin < col_end) cuts[n_cuts++] = w.col_begin;
    if (w.col_end > col_begin && w.col_end < col_end) cuts[n_cuts++] = w.col_end;
  }
  cuts[n_cuts++] = col_end;
  // Insertion sort: a few dozen cuts at most, mostly in order already.
  for (std::size_t i = 2; i + 1 < n_cuts; ++i) {
    const std::int32_t c = cuts[i];
    std::size_t k = i;
    for (; k > 1 && cuts[k - 1] > c; --k) cuts[k] = cuts[k - 1];
    cuts[k] = c;
  }
  std::size_t n_out = 0;
  for (std::size_t k = 0; k + 1 < n_cuts; ++k) {
    const std::int32_t a = cuts[k];
    if (a == cuts[k + 1]) continue;
    BoundSegment seg{a, cuts[k + 1], 0.0, 0.0};
    // No edge lies strictly inside the segment, so a window holds all of it or none.
    for (std::size_t j = 0; j < in_reach_; ++j) {
      const CellWindow& w = reach_cells_[j];
      if (row < w.row_begin || row >= w.row_end || a < w.col_begin || a >= w.col_end) continue;
      seg.bound += reach_bound_[j];
      seg.count += 1.0;
    }
    out[n_out++] = seg;
  }
  return n_out;
}

}  // namespace dfcov::ctrl
