#pragma once
// The cells one tick works on, and what every pass over them needs, computed once per tick
// (docs/framework.md §4.3): the agent's window grown by the farthest it can move in one period,
// so its window now and after any allowed step both lie inside. The coverage term fills the
// own ADF at the current pose; the descent check reuses everything and evaluates only the own
// ADF at each trial pose.
#include <array>
#include <cstddef>
#include <cstdint>

#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/common/status.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/adf/adf_distance_bound.hpp"
#include "dfcov/controller/adf/adf_raster.hpp"
#include "dfcov/controller/capacity.hpp"

#ifndef DFCOV_MAX_WORK_CELLS
#define DFCOV_MAX_WORK_CELLS (DFCOV_MAX_WINDOW_SIDE_CELLS * DFCOV_MAX_WINDOW_SIDE_CELLS)
#endif

namespace dfcov::ctrl {

class TaskField;

inline constexpr std::size_t kMaxWorkCells = DFCOV_MAX_WORK_CELLS;

// A neighbour whose ADF enters the partial cTDF, with what bounds its change in one period.
struct CoveringNeighbour {
  PlacedAdf adf{};
  double reach_m = 0.0;     // the farthest its position can move in one period (v_max·T)
  double turn_rad = 0.0;    // … its heading (ω_max·T)
};

// A stretch of one row of the work area over which the covering neighbours' bound is one
// constant: `count` neighbours can change each of its cells, by at most `bound` together.
struct BoundSegment {
  std::int32_t col_begin = 0;
  std::int32_t col_end = 0;
  double bound = 0.0;
  double count = 0.0;
};
// Each neighbour's window splits a row at most twice, and the block's rows likewise.
inline constexpr std::size_t kMaxBoundSegments = 2 * kMaxNeighbours + 1;
inline constexpr std::size_t kMaxBoundBands = 2 * kMaxNeighbours + 1;

class WorkArea {
 public:
  // The block of cells for an ADF at `pose` that may move by reach_m: capacity_exceeded when
  // it is wider or taller than kMaxWindowSideCells.
  // Whether every such block fits, wherever the ADF is on the map.
  static bool fits(const GridSpec& grid, const AdfParams& own, double reach_m);
  static Status block_for(const GridSpec& grid, const AdfParams& own, const Pose& pose, double reach_m,
                          CellWindow& block);

  // Fills d*, σ (unit weights when the span is empty or 1 on every cell of the block) and Σ_j d_j
  // of the covering neighbours over the block, and clears the own-ADF buffer.
  Status prepare(const TaskField& task, Span<const float> weights, const PlacedAdf& own, double reach_m,
                 Span<const CoveringNeighbour> neighbours);

  // Σ_j b_j(c), a bound on how much the covering neighbours can change each cell in one
  // period (docs/framework.md §9.2), over columns [col_begin, col_end) of `row`, as segments
  // in column order that tile the range: it is constant between the edges of the neighbours'
  // reach windows. Writes at most kMaxBoundSegments into `out`; returns how many. Each b_j is
  // summed in neighbour order, as a per-cell sum would be.
  std::size_t bound_segments(std::int32_t row, std::int32_t col_begin, std::int32_t col_end, BoundSegment* out) const;
  // bound_segments over the whole width of the block at `row`. Rows crossed by the same reach
  // windows share their segments, so they are found once per band of such rows, on first use
  // in a tick, and every descent trial reuses them.
  Span<const BoundSegment> row_segments(std::int32_t row);
  // Whether σ is 1 on every cell of the block: the kernels skip the products.
  bool unit_weights() const { return unit_weights_; }

  const GridSpec& grid() const { return grid_; }
  const CellWindow& block() const { return block_; }
  std::int32_t stride() const { return block_.col_end - block_.col_begin; }
  std::size_t offset(std::int32_t col, std::int32_t row) const {
    return static_cast<std::size_t>(row - block_.row_begin) * static_cast<std::size_t>(stride()) +
           static_cast<std::size_t>(col - block_.col_begin);
  }
  std::size_t neighbours_overlapping() const { return overlapping_; }
  // Covering neighbours whose window, grown by their reach, reaches the block.
  std::size_t neighbours_in_reach() const { return in_reach_; }
  // The j-th of them: its cells (its window grown by its reach, clipped to the block) and its
  // position.
  const CellWindow& reach_cells(std::size_t j) const { return reach_cells_[j]; }
  Vec2 reach_centre(std::size_t j) const { return reach_neighbour_[j].adf.pose.position(); }

  // For the refined charge (descent_check.hpp), set up by prepare_refinement on first use in
  // a tick: each neighbour's bound by distance, and Σ_j b_j(c) at most over each square of
  // kBoundBlockCells × kBoundBlockCells cells (every neighbour that can reach the square).
  void prepare_refinement();
  const AdfDistanceBound& distance_bound(std::size_t j) const { return bound_cache_[bound_slot_[j]]; }
  double block_bound(std::int32_t col, std::int32_t row) const {
    return block_bound_[static_cast<std::size_t>((row - block_.row_begin) / kBoundBlockCells) * blocks_across_ +
                        static_cast<std::size_t>((col - block_.col_begin) / kBoundBlockCells)];
  }
  static constexpr std::int32_t kBoundBlockCells = 4;

  const double* desired() const { return desired_.data(); }
  const double* weight() const { return weight_.data(); }
  const double* others() const { return others_.data(); }
  // The own ADF at the current pose; written by coverage_term, read by the descent check.
  double* own_now() { return own_now_.data(); }
  const double* own_now() const { return own_now_.data(); }
  // Which own ADF own_now() holds over which cells, once coverage_term has written it (until
  // the next prepare): the agent credits that pose to its estimate at its next tick from these
  // values rather than evaluating the ADF again.
  void note_own_values(const PlacedAdf& adf, const CellWindow& cells) {
    own_values_adf_ = adf;
    own_values_cells_ = cells;
    own_values_known_ = !cells.empty();
  }
  bool own_values_known() const { return own_values_known_; }
  const PlacedAdf& own_values_adf() const { return own_values_adf_; }
  const CellWindow& own_values_cells() const { return own_values_cells_; }

 private:
  // others_ = the raster's values over the block (0 outside its window).
  void write_first(const AdfRaster& raster);
  void build_bands();

  GridSpec grid_{};
  CellWindow block_{};
  std::size_t overlapping_ = 0;
  bool unit_weights_ = true;
  // The covering neighbours that can act on the block: where (their window grown by their
  // reach, clipped to the block) and by how much (b_j) in one period.
  std::size_t in_reach_ = 0;
  std::array<CellWindow, kMaxNeighbours> reach_cells_{};
  std::array<double, kMaxNeighbours> reach_bound_{};
  std::array<CoveringNeighbour, kMaxNeighbours> reach_neighbour_{};
  // Distance bounds kept from tick to tick: they depend on a neighbour's ADF and limits only.
  bool refinement_ready_ = false;
  std::array<AdfDistanceBound, kMaxNeighbours> bound_cache_{};
  std::size_t bound_cache_size_ = 0;
  std::size_t bound_cache_next_ = 0;
  std::array<std::uint8_t, kMaxNeighbours> bound_slot_{};
  static constexpr std::size_t kMaxBoundBlocksAcross =
      static_cast<std::size_t>((kMaxWindowSideCells + kBoundBlockCells - 1) / kBoundBlockCells);
  std::size_t blocks_across_ = 0;
  std::array<double, kMaxBoundBlocksAcross * kMaxBoundBlocksAcross> block_bound_{};
  // The bound's segments, a band of rows at a time (row_segments).
  bool bands_ready_ = false;
  std::array<std::uint8_t, kMaxWindowSideCells> band_of_row_{};
  PlacedAdf own_values_adf_{};
  CellWindow own_values_cells_{};
  bool own_values_known_ = false;
  std::array<std::size_t, kMaxBoundBands> band_size_{};
  std::array<std::array<BoundSegment, kMaxBoundSegments>, kMaxBoundBands> band_segments_{};
  // On cache lines (kHotBufferAlign), so that the packed loads of the row kernels do not move
  // with the members before them: one counter added elsewhere once cost a tick 4–8 %.
  alignas(kHotBufferAlign) std::array<double, kMaxWorkCells> desired_{};
  alignas(kHotBufferAlign) std::array<double, kMaxWorkCells> weight_{};
  alignas(kHotBufferAlign) std::array<double, kMaxWorkCells> others_{};
  alignas(kHotBufferAlign) std::array<double, kMaxWorkCells> own_now_{};
};

}  // namespace dfcov::ctrl
