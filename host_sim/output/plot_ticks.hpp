#pragma once
// Axis ranges and tick values that a reader can interpolate between: steps of 1, 2 or 5 × 10^k
// on linear axes, decades on logarithmic ones.
#include <string>
#include <vector>

namespace dfcov::sim::plot_detail {

struct AxisRange {
  double lo = 0.0;
  double hi = 1.0;
};

struct Tick {
  double value = 0.0;
  std::string label;  // empty for minor ticks
  bool major = true;  // minor ticks get a fainter grid line and no label
};

// Smallest step of the form {1, 2, 5} × 10^k that is ≥ raw_step (raw_step > 0, finite).
double nice_step(double raw_step);

// A non-empty range for data that spans nothing (one value, or all values equal), so the
// axis still has a scale: ±10 % around a non-zero value, ±1 around zero.
AxisRange widen_if_degenerate(AxisRange range);

// Grows [lo, hi] by `fraction` of its width on each side so that extremes do not sit on the
// frame, but never across zero: a quantity that cannot go negative keeps its axis at 0.
AxisRange padded_range(AxisRange range, double fraction);

// Grows [lo, hi] (lo > 0) outwards to whole decades; at least one decade.
AxisRange decade_range(AxisRange range);

// Major ticks at multiples of the nice step that lie inside [lo, hi].
std::vector<Tick> linear_ticks(AxisRange range, int target_ticks);

// Major ticks at decades inside [lo, hi] (labelled every n-th decade when there are many),
// minor ticks at 2…9 × 10^k when the axis spans few enough decades for them to be legible.
std::vector<Tick> log_ticks(AxisRange range);

// Label of `value` on an axis whose ticks are `step` apart: enough decimals to tell
// neighbouring ticks apart, never "-0".
std::string format_linear_tick(double value, double step);

// Label of 10^exponent: plain decimals near 1 ("0.01", "1000"), otherwise "1e-05".
std::string format_decade(int exponent);

}  // namespace dfcov::sim::plot_detail
