#pragma once
// The cells one tick works on, and what every pass over them needs, computed once per tick
// (docs/framework.md §4.3): the agent's window grown by the farthest it can move in one period,
// so its window now and after any allowed step both lie inside. The coverage term fills the
// own ADF at the current pose; the descent check reuses everything and evaluates only the own
// ADF at each trial pose.
#include <array>
#include <cstddef>

#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/common/status.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/adf/adf_raster.hpp"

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

class WorkArea {
 public:
  // The block of cells for an ADF at `pose` that may move by reach_m: capacity_exceeded when
  // it is wider or taller than kMaxWindowSideCells.
  // Whether every such block fits, wherever the ADF is on the map.
  static bool fits(const GridSpec& grid, const AdfParams& own, double reach_m);
  static Status block_for(const GridSpec& grid, const AdfParams& own, const Pose& pose, double reach_m,
                          CellWindow& block);

  // Fills d*, σ (an empty span: 1) and Σ_j d_j of the covering neighbours over the block, and
  // clears the own-ADF and neighbour-bound buffers.
  Status prepare(const TaskField& task, Span<const float> weights, const PlacedAdf& own, double reach_m,
                 Span<const CoveringNeighbour> neighbours);

  // Σ_j b_j(c): a bound on how much the covering neighbours can change each cell in one
  // period (computed on first use in a tick; docs/framework.md §9.2).
  const double* neighbour_bound();
  // How many neighbours' b_j make up neighbour_bound() at each cell (after neighbour_bound()).
  const double* neighbour_count() const { return count_.data(); }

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

  const double* desired() const { return desired_.data(); }
  const double* weight() const { return weight_.data(); }
  const double* others() const { return others_.data(); }
  // The own ADF at the current pose; written by coverage_term, read by the descent check.
  double* own_now() { return own_now_.data(); }
  const double* own_now() const { return own_now_.data(); }

 private:
  GridSpec grid_{};
  CellWindow block_{};
  std::size_t overlapping_ = 0;
  std::size_t in_reach_ = 0;
  bool bound_ready_ = false;
  Span<const CoveringNeighbour> neighbours_{};
  std::array<double, kMaxWorkCells> desired_{};
  std::array<double, kMaxWorkCells> weight_{};
  std::array<double, kMaxWorkCells> others_{};
  std::array<double, kMaxWorkCells> own_now_{};
  std::array<double, kMaxWorkCells> bound_{};
  std::array<double, kMaxWorkCells> count_{};
};

}  // namespace dfcov::ctrl
