#pragma once
// Mapping data to pixels and drawing the frame, grid, ticks and labels around a plot area.
#include <cairo.h>

#include <string>
#include <vector>

#include "output/plot_canvas.hpp"
#include "output/plot_ticks.hpp"

namespace dfcov::sim::plot_detail {

// Text sizes shared by every plot so that pictures of one run look alike.
inline TextStyle title_style() { return TextStyle{18.0, true, {0.1, 0.1, 0.1}, false}; }
inline TextStyle axis_label_style() { return TextStyle{14.0, false, {0.1, 0.1, 0.1}, false}; }
inline TextStyle tick_label_style() { return TextStyle{12.0, false, {0.25, 0.25, 0.25}, false}; }

constexpr double kTickLength_px = 5.0;
constexpr double kTickLabelGap_px = 4.0;
constexpr double kAxisLabelGap_px = 10.0;

struct AxisScale {
  AxisRange range;
  double px_at_lo = 0.0;  // for a y axis the bottom of the plot area
  double px_at_hi = 1.0;
  bool log = false;

  double to_px(double value) const;
};

double widest_tick_label_px(cairo_t* cr, const std::vector<Tick>& ticks);

// Room the y axis needs left of the plot area: tick marks, tick labels and the rotated label.
double y_axis_margin_px(cairo_t* cr, const std::vector<Tick>& ticks, bool with_label);

// Room the x axis needs below the plot area.
double x_axis_margin_px(bool with_label);

void draw_grid(cairo_t* cr, const PixelRect& area, const AxisScale& x,
               const std::vector<Tick>& x_ticks, const AxisScale& y,
               const std::vector<Tick>& y_ticks);

void draw_frame(cairo_t* cr, const PixelRect& area);

void draw_x_axis(cairo_t* cr, const PixelRect& area, const AxisScale& x,
                 const std::vector<Tick>& ticks, const std::string& label);

void draw_y_axis(cairo_t* cr, const PixelRect& area, const AxisScale& y,
                 const std::vector<Tick>& ticks, const std::string& label);

// Centred at the top of the picture, shortened if it does not fit.
void draw_title(cairo_t* cr, double canvas_width_px, const std::string& title);
constexpr double kTitleBand_px = 48.0;  // top margin that leaves room for the title

}  // namespace dfcov::sim::plot_detail
