#pragma once
// Where a line plot puts its parts: canvas size, data area, axis scales and ticks, legend.
// Separate from the drawing so that tests can find the data area in the written picture.
#include <cstddef>
#include <optional>
#include <vector>

#include "output/plot.hpp"
#include "output/plot_axes.hpp"
#include "output/plot_legend.hpp"

namespace dfcov::sim::plot_detail {

constexpr int kLinePlotWidth_px = 1000;
constexpr int kLinePlotHeight_px = 650;

// More series than this are drawn thinner, and a legend with more labels than this is
// dropped: 28 pairwise-distance curves are read as a band, not one by one.
constexpr std::size_t kMaxLegendSeries = 12;

// A point is drawn when both coordinates are finite and, on a log axis, y > 0.
bool is_plottable(double x, double y, bool log_y);

struct LinePlotLayout {
  PixelRect area;  // the data area inside the frame
  AxisScale x;
  AxisScale y;
  std::vector<Tick> x_ticks;
  std::vector<Tick> y_ticks;
  std::optional<Legend> legend;  // absent when no series is labelled or there are too many
  double legend_left_px = 0.0;
  bool thin_lines = false;
  bool has_data = false;  // at least one plottable point
};

// Expects series with matching x/y sizes (write_line_plot_png checks that first).
LinePlotLayout line_plot_layout(cairo_t* measure, const LinePlot& plot);

}  // namespace dfcov::sim::plot_detail
