#include <array>
#include <cmath>
#include <cstddef>

#include "output/colour.hpp"

namespace dfcov::sim::plot_detail {

namespace {
// Viridis sampled at t = 0, 0.1, …, 1 (matplotlib's values). Eleven stops interpolated
// linearly in sRGB stay within a couple of levels of the full 256-entry table.
constexpr std::array<std::array<unsigned char, 3>, 11> kViridisStops = {{
    {68, 1, 84},
    {72, 36, 117},
    {65, 68, 135},
    {53, 95, 141},
    {42, 120, 142},
    {33, 145, 140},
    {34, 168, 132},
    {68, 191, 112},
    {122, 209, 81},
    {189, 223, 38},
    {253, 231, 37},
}};

double channel(std::size_t stop, std::size_t c) {
  return static_cast<double>(kViridisStops[stop][c]) / 255.0;
}
}  // namespace

Rgb viridis(double t) {
  if (!(t > 0.0)) t = 0.0;  // also catches NaN
  if (t > 1.0) t = 1.0;
  const double last = static_cast<double>(kViridisStops.size() - 1);
  const double pos = t * last;
  const auto lower = static_cast<std::size_t>(std::floor(pos));
  const std::size_t upper = lower + 1 < kViridisStops.size() ? lower + 1 : lower;
  const double f = pos - static_cast<double>(lower);
  const auto mix = [&](std::size_t c) {
    return channel(lower, c) + (channel(upper, c) - channel(lower, c)) * f;
  };
  return Rgb{mix(0), mix(1), mix(2)};
}

}  // namespace dfcov::sim::plot_detail
