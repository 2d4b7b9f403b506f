#pragma once
// Where a map picture puts its parts. The data area keeps metres equal in x and y, so the
// canvas size follows the extent's aspect ratio instead of being fixed.
#include <optional>
#include <vector>

#include "output/plot.hpp"
#include "output/plot_axes.hpp"
#include "output/plot_legend.hpp"

namespace dfcov::sim::plot_detail {

struct MapLayout {
  int width_px = 0;
  int height_px = 0;
  PixelRect area;  // the heatmap; whole pixels so that cell edges and the frame are sharp
  AxisScale x;
  AxisScale y;
  std::vector<Tick> x_ticks;
  std::vector<Tick> y_ticks;
  PixelRect colour_bar;
  AxisScale colour;  // value → pixel row of the colour bar
  std::vector<Tick> colour_ticks;
  double colour_label_x_px = 0.0;  // centre of the rotated colour bar label
  std::optional<Legend> legend;    // labelled paths
  double legend_left_px = 0.0;
};

// Expects a picture that write_map_png has validated (positive size, finite extent).
MapLayout map_layout(cairo_t* measure, const MapPicture& picture);

}  // namespace dfcov::sim::plot_detail
