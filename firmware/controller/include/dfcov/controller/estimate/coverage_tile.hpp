#pragma once
// A coverage summary as it travels between agents (docs/framework.md §8): a square block of the
// sender's estimate Î, quantised down to 16 bits so that the receiver never learns more
// coverage than there was.
#include <array>
#include <cmath>
#include <cstdint>

namespace dfcov::ctrl {

inline constexpr std::int32_t kTileSideCells = 16;
inline constexpr std::int32_t kTileCells = kTileSideCells * kTileSideCells;
inline constexpr std::uint16_t kTileMaxCount = 65535;
inline constexpr std::int32_t kTileOccupiedWords = kTileCells / 64;

struct CoverageTile {
  std::uint16_t source_id = 0;
  double time_s = 0.0;             // when the sender's estimate had these values
  std::int32_t tile_col = 0;       // tile coordinates: cells [16·tile_col, 16·tile_col + 16)
  std::int32_t tile_row = 0;
  double coverage_per_count = 0.0;  // value of one quantisation step, > 0
  std::array<std::uint16_t, kTileCells> counts{};  // row-major within the tile, row 0 at the bottom
  // Cells the sender has seen occupied by an obstacle (bit k of word k/64 for the k-th cell,
  // same order as counts): the receiver gives them σ = 0 too (docs/framework.md §13).
  std::array<std::uint64_t, kTileOccupiedWords> occupied{};
};

// The quantisation step for a task needing C*: values up to 2·C* are represented, higher
// ones are clamped down (they are covered either way).
constexpr double tile_step_for(double required_coverage) {
  return 2.0 * required_coverage / kTileMaxCount;
}

// The largest count q in [0, kTileMaxCount] with q·step ≤ value: the decoded value never exceeds
// `value`, and falls short of it by less than one step (below the clamp). inverse_step must be
// 1/step: it only gives the first guess (a multiplication, where value/step would be a division
// per cell), which the two corrections then make exact.
// Inline: make_tile calls it for every cell of a tile.
inline std::uint16_t quantise_down(double value, double step, double inverse_step) {
  if (!(value > 0.0) || !(step > 0.0)) return 0;  // also NaN
  // A step so small that 1/step overflows would make the guess useless and the correction long.
  double guess = std::isfinite(inverse_step) ? value * inverse_step : value / step;
  if (!(guess < kTileMaxCount)) guess = kTileMaxCount;  // also +∞ and a NaN inverse
  std::int32_t q = static_cast<std::int32_t>(guess);  // truncation: the floor, as guess ≥ 0
  while (q > 0 && q * step > value) --q;
  while (q < kTileMaxCount && (q + 1) * step <= value) ++q;
  return static_cast<std::uint16_t>(q);
}

inline std::uint16_t quantise_down(double value, double step) { return quantise_down(value, step, 1.0 / step); }

}  // namespace dfcov::ctrl
