#include "dfcov/controller/estimate/coverage_tile.hpp"

#include <cmath>

namespace dfcov::ctrl {

std::uint16_t quantise_down(double value, double step) {
  if (!(value > 0.0) || !(step > 0.0)) return 0;  // also NaN
  const double counts = std::floor(value / step);
  std::uint16_t q = counts >= kTileMaxCount ? kTileMaxCount : static_cast<std::uint16_t>(counts);
  // value/step can round up across an integer; the decoded value must not exceed `value`.
  while (q > 0 && q * step > value) --q;
  return q;
}

}  // namespace dfcov::ctrl
