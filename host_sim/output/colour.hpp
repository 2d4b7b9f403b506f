#pragma once
// Colours of the PNG plots: a qualitative palette for series and a perceptual map for fields.
// Internal to the plot module; exposed so tests can look for the colours they expect.
#include <cstddef>

namespace dfcov::sim::plot_detail {

struct Rgb {
  double r = 0.0;  // each channel in [0, 1]
  double g = 0.0;
  double b = 0.0;
};

// Matplotlib's "tab10": distinct hues that stay distinguishable for common colour blindness.
constexpr std::size_t kPaletteSize = 10;

// Colour of series (or path, or marker) number `index`; cycles after kPaletteSize.
Rgb palette_colour(std::size_t index);

// Viridis, interpolated from a small table: t ≤ 0 gives the dark purple end, t ≥ 1 the
// yellow end, NaN gives the low end (callers that want a "no data" colour check first).
Rgb viridis(double t);

}  // namespace dfcov::sim::plot_detail
