#include "output/plot_ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dfcov::sim::plot_detail {

namespace {
// Tolerance, in units of the step, for values that should sit exactly on a tick but miss it
// by rounding error.
constexpr double kStepSlack = 1e-9;
// More ticks than this means a caller passed a range no axis can show; returning none beats
// looping for ever (a step below the spacing of doubles at `lo` would never advance).
constexpr double kMaxTicks = 1000.0;

bool is_finite_range(AxisRange range) {
  return std::isfinite(range.lo) && std::isfinite(range.hi) && range.hi > range.lo;
}

double step_for(AxisRange range, int target_ticks) {
  const int intervals = std::max(target_ticks, 1);
  return nice_step((range.hi - range.lo) / static_cast<double>(intervals));
}
}  // namespace

double nice_step(double raw_step) {
  if (!(raw_step > 0.0) || !std::isfinite(raw_step)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw_step)));
  for (const double mantissa : {1.0, 2.0, 5.0, 10.0}) {
    const double step = mantissa * decade;
    if (step >= raw_step * (1.0 - kStepSlack)) return step;
  }
  return 10.0 * decade;
}

AxisRange widen_if_degenerate(AxisRange range) {
  if (range.hi > range.lo) return range;
  const double centre = range.lo;
  const double half_width = centre != 0.0 ? std::fabs(centre) * 0.1 : 1.0;
  return AxisRange{centre - half_width, centre + half_width};
}

AxisRange padded_range(AxisRange range, double fraction) {
  range = widen_if_degenerate(range);
  const double pad = (range.hi - range.lo) * fraction;
  AxisRange padded{range.lo - pad, range.hi + pad};
  if (range.lo >= 0.0 && padded.lo < 0.0) padded.lo = 0.0;
  if (range.hi <= 0.0 && padded.hi > 0.0) padded.hi = 0.0;
  return padded;
}

AxisRange decade_range(AxisRange range) {
  const double lo_exp = std::floor(std::log10(range.lo) + kStepSlack);
  double hi_exp = std::ceil(std::log10(range.hi) - kStepSlack);
  if (hi_exp <= lo_exp) hi_exp = lo_exp + 1.0;
  return AxisRange{std::pow(10.0, lo_exp), std::pow(10.0, hi_exp)};
}

std::vector<Tick> linear_ticks(AxisRange range, int target_ticks) {
  std::vector<Tick> ticks;
  if (!is_finite_range(range)) return ticks;
  const double step = step_for(range, target_ticks);
  // Index-based so that tick values do not accumulate rounding error.
  const double first = std::ceil(range.lo / step - kStepSlack);
  const double last = std::floor(range.hi / step + kStepSlack);
  if (!(last - first < kMaxTicks) || first + 1.0 == first) return ticks;
  for (double k = first; k <= last; k += 1.0) {
    const double value = k * step;
    ticks.push_back(Tick{value, format_linear_tick(value, step), true});
  }
  return ticks;
}

std::vector<Tick> log_ticks(AxisRange range) {
  std::vector<Tick> ticks;
  if (!is_finite_range(range) || !(range.lo > 0.0)) return ticks;
  const int lo_exp = static_cast<int>(std::floor(std::log10(range.lo) + kStepSlack));
  const int hi_exp = static_cast<int>(std::ceil(std::log10(range.hi) - kStepSlack));
  const int decades = std::max(hi_exp - lo_exp, 1);
  // About eight labels fit along the axis; beyond that label every n-th decade.
  const int label_every = (decades + 7) / 8;
  const bool with_minor = decades <= 6;
  for (int e = lo_exp; e <= hi_exp; ++e) {
    const double decade = std::pow(10.0, e);
    if (decade >= range.lo * (1.0 - kStepSlack) && decade <= range.hi * (1.0 + kStepSlack)) {
      const bool labelled = (e - lo_exp) % label_every == 0;
      ticks.push_back(Tick{decade, labelled ? format_decade(e) : std::string(), true});
    }
    if (!with_minor) continue;
    for (int m = 2; m <= 9; ++m) {
      const double value = m * decade;
      if (value > range.lo && value < range.hi) ticks.push_back(Tick{value, {}, false});
    }
  }
  return ticks;
}

std::string format_linear_tick(double value, double step) {
  if (std::fabs(value) < step * kStepSlack) value = 0.0;  // no "-0" from rounding
  char text[64];
  const double magnitude = std::fabs(value);
  if (magnitude >= 1e6 || (step < 1e-4 && value != 0.0)) {
    std::snprintf(text, sizeof text, "%.4g", value);
  } else {
    const int decimals =
        std::clamp(static_cast<int>(-std::floor(std::log10(step) + kStepSlack)), 0, 6);
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
  }
  return text;
}

std::string format_decade(int exponent) {
  char text[32];
  if (exponent >= -3 && exponent <= 4) {
    std::snprintf(text, sizeof text, "%.*f", std::max(-exponent, 0), std::pow(10.0, exponent));
  } else {
    std::snprintf(text, sizeof text, "1e%d", exponent);
  }
  return text;
}

}  // namespace dfcov::sim::plot_detail
