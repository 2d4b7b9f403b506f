#include "output/line_plot_layout.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "output/colour.hpp"

namespace dfcov::sim::plot_detail {

namespace {
constexpr double kRightMargin_px = 24.0;
constexpr double kLegendGap_px = 16.0;
constexpr double kMaxLegendLabel_px = 170.0;
// One tick label per this many pixels keeps labels from crowding each other.
constexpr double kPxPerXTick = 110.0;
constexpr double kPxPerYTick = 70.0;

struct Extremes {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

int target_ticks(double length_px, double px_per_tick) {
  return std::max(2, static_cast<int>(length_px / px_per_tick));
}

std::optional<Legend> make_legend(cairo_t* measure, const LinePlot& plot, double height_px) {
  std::vector<LegendEntry> entries;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    if (!plot.series[i].label.empty()) {
      entries.push_back(LegendEntry{plot.series[i].label, palette_colour(i)});
    }
  }
  if (entries.empty() || entries.size() > kMaxLegendSeries) return std::nullopt;
  return Legend(measure, std::move(entries), kMaxLegendLabel_px, Legend::rows_fitting(height_px));
}

AxisRange y_data_range(const LinePlot& plot, bool* has_data) {
  Extremes y;
  for (const PlotSeries& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (is_plottable(s.x[i], s.y[i], plot.log_y)) y.add(s.y[i]);
    }
  }
  *has_data = !y.empty();
  for (const HorizontalLine& line : plot.reference_lines) {
    if (is_plottable(0.0, line.y, plot.log_y)) y.add(line.y);
  }
  if (y.empty()) return plot.log_y ? AxisRange{1.0, 10.0} : AxisRange{0.0, 1.0};
  return AxisRange{y.lo, y.hi};
}

AxisRange x_data_range(const LinePlot& plot) {
  Extremes x;
  for (const PlotSeries& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (is_plottable(s.x[i], s.y[i], plot.log_y)) x.add(s.x[i]);
    }
  }
  if (x.empty()) return AxisRange{0.0, 1.0};
  return AxisRange{x.lo, x.hi};
}

// Data a little inside the frame on y; on x (usually time) the data spans the frame exactly.
constexpr double kYPadFraction = 0.04;

AxisRange y_axis_range(const LinePlot& plot, AxisRange data) {
  if (plot.log_y) return decade_range(data);
  if (plot.y_from_zero) {
    data.lo = std::min(data.lo, 0.0);
    data.hi = std::max(data.hi, 0.0);
    if (data.hi == data.lo) data.hi = 1.0;  // all zero: show [0, 1] rather than [−1, 1]
  }
  return padded_range(data, kYPadFraction);
}
}  // namespace

bool is_plottable(double x, double y, bool log_y) {
  return std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0.0);
}

LinePlotLayout line_plot_layout(cairo_t* measure, const LinePlot& plot) {
  LinePlotLayout layout;
  const double top_px = kTitleBand_px;
  const double bottom_px = kLinePlotHeight_px - x_axis_margin_px(!plot.x_label.empty());
  const double height_px = bottom_px - top_px;

  const AxisRange y_data = y_data_range(plot, &layout.has_data);
  const int y_target = target_ticks(height_px, kPxPerYTick);
  const AxisRange y_range = y_axis_range(plot, y_data);
  layout.y_ticks = plot.log_y ? log_ticks(y_range) : linear_ticks(y_range, y_target);

  layout.thin_lines = plot.series.size() > kMaxLegendSeries;
  layout.legend = make_legend(measure, plot, height_px);
  double right_px = kLinePlotWidth_px - kRightMargin_px;
  if (layout.legend) right_px -= layout.legend->width_px() + kLegendGap_px;
  const double left_px = y_axis_margin_px(measure, layout.y_ticks, !plot.y_label.empty());
  layout.area = PixelRect{left_px, top_px, right_px - left_px, height_px};
  layout.legend_left_px = layout.area.right_px() + kLegendGap_px;

  const int x_target = target_ticks(layout.area.width_px, kPxPerXTick);
  const AxisRange x_range = widen_if_degenerate(x_data_range(plot));
  layout.x_ticks = linear_ticks(x_range, x_target);

  layout.x = AxisScale{x_range, layout.area.left_px, layout.area.right_px(), false};
  layout.y = AxisScale{y_range, layout.area.bottom_px(), layout.area.top_px, plot.log_y};
  return layout;
}

}  // namespace dfcov::sim::plot_detail
