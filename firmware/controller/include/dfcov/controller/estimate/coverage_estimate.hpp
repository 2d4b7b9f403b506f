#pragma once
// Each agent's own estimate Î of the attained coverage I on its fixed-size map (§7).
//
// Two layers, both never above the truth:
//  - direct: what this agent can integrate itself: its own ADF and every neighbour's, from
//    time-stamped pose samples held for one sample period each (zero-order hold). A sample that
//    is late, duplicated or out of order adds nothing: each source's time only moves forward.
//    A gap longer than the source's hold time (lost samples) is credited only for the hold time,
//    so the estimate misses coverage rather than inventing it;
//  - merged: the maximum of the tiles received from neighbours, each decayed to the present.
// Î = max(direct, merged). Adding on top of the merged layer could count a contribution twice
// (the tile may already hold it); the maximum of two under-estimates cannot.
#include <array>
#include <cstdint>

#include "dfcov/common/fixed_vector.hpp"
#include "dfcov/common/grid.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/adf/adf_raster.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/estimate/coverage_tile.hpp"

namespace dfcov::ctrl {

// An ADF whose values are already known over `cells`, as AdfRaster evaluates them on `grid`:
// `values` is row-major over `block`, which holds `cells`. The agent's own ADF of its last
// tick, which the tick's coverage pass has just evaluated; in the simulator, also another
// agent's (AgentController::last_own_values), so that its receivers need not evaluate it again.
struct EvaluatedAdf {
  GridSpec grid{};
  PlacedAdf adf{};
  CellWindow cells{};
  const double* values = nullptr;
  CellWindow block{};
  const double* at(std::int32_t map_col, std::int32_t map_row) const {
    return values + static_cast<std::ptrdiff_t>(map_row - block.row_begin) * (block.col_end - block.col_begin) +
           (map_col - block.col_begin);
  }
};

// One time-stamped pose sample of an agent (own or neighbour).
struct CoverageSample {
  std::uint16_t source_id = 0;
  double time_s = 0.0;  // when the pose was measured
  double hold_s = 0.0;  // how long the sender holds it: its broadcast period, > 0
  PlacedAdf adf{};
};

enum class SampleOutcome : std::uint8_t {
  integrated = 0,  // the previous sample's pose was credited up to this sample's time
  first = 1,       // first sample of this source: remembered, nothing to credit yet
  stale = 2,       // not newer than the last one of this source: ignored
  rejected = 3,    // non-finite, bad parameters, a time after the estimate's, or no room
};

class CoverageEstimate {
 public:
  // decay_rate_per_s = δ ≤ 0 (0 for effective coverage). Clears everything.
  Status configure(const GridSpec& grid, double decay_rate_per_s, double required_coverage);
  void clear();

  // Brings both layers to time_s (decay for persistent tasks). Time never goes back.
  Status advance_to(double time_s);

  // When the pose that `sample` ends is `held`'s, `held` was evaluated on this map's grid and
  // covers the ADF's whole window on the map, its values are added instead of evaluating the
  // ADF again (the same values, so the same bits); any other `held` is ignored.
  SampleOutcome add_sample(const CoverageSample& sample, const EvaluatedAdf* held = nullptr);
  Status merge_tile(const CoverageTile& tile);
  // Fills `tile` with Î over tile (tile_col, tile_row), quantised down, stamped now.
  Status make_tile(std::uint16_t source_id, std::int32_t tile_col, std::int32_t tile_row,
                   CoverageTile& tile) const;

  double value(std::size_t cell) const {
    const double d = direct_[cell];
    const double m = merged_[cell];
    return (d > m ? d : m) * scale_;
  }
  // Î of `count` consecutive cells from map index `first` into out.
  void values_row(std::size_t first, std::int32_t count, double* out) const;
  // max(0, required − Î) of the same cells: what the task still asks for there, in one pass.
  void missing_row(std::size_t first, std::int32_t count, double required, double* out) const;
  const GridSpec& grid() const { return grid_; }
  double time_s() const { return time_s_; }
  std::int32_t tile_cols() const { return (grid_.cols + kTileSideCells - 1) / kTileSideCells; }
  std::int32_t tile_rows() const { return (grid_.rows + kTileSideCells - 1) / kTileSideCells; }

 private:
  struct SourceTrack {
    std::uint16_t id = 0;
    double time_s = 0.0;
    double hold_s = 0.0;
    PlacedAdf adf{};
  };
  // Coverage gained at a cell over `duration_s` from an ADF value, decayed over the age of the
  // interval's end: d·(1 − e^{δΔ})/(−δ)·e^{δ·age} (d·Δ for δ = 0), the exact closed form (1.13).
  double credit(double duration_s, double age_s) const;
  void add_adf(const PlacedAdf& adf, double gain);
  // add_adf from known values, when they are those of the ADF's whole window on the map.
  bool add_evaluated(const EvaluatedAdf& held, const PlacedAdf& adf, double gain);

  // Persistent decay is lazy: both layers hold Î/scale_, and advance_to only shrinks scale_
  // (no pass over the map per tick); a rare renormalisation keeps the stored values finite.
  void renormalise();

  GridSpec grid_{};
  double decay_rate_per_s_ = 0.0;
  double scale_ = 1.0;
  double tile_step_ = 1.0;
  double time_s_ = 0.0;
  bool configured_ = false;
  FixedVector<SourceTrack, kMaxNeighbours + 1> sources_{};
  // Doubles: a float would round a long sum of small credits above the truth.
  alignas(kHotBufferAlign) std::array<double, kMaxMapCells> direct_{};
  alignas(kHotBufferAlign) std::array<double, kMaxMapCells> merged_{};
};

}  // namespace dfcov::ctrl
