#include "output/plot_axes.hpp"

#include <algorithm>
#include <cmath>

#include "dfcov/common/geometry.hpp"

namespace dfcov::sim::plot_detail {

namespace {
const Rgb kFrameColour{0.2, 0.2, 0.2};
const Rgb kMajorGridColour{0.88, 0.88, 0.88};
const Rgb kMinorGridColour{0.95, 0.95, 0.95};

bool inside(double px, double a_px, double b_px) {
  const double slack_px = 0.5;  // ticks at the very ends land on the frame, keep them
  return px >= std::min(a_px, b_px) - slack_px && px <= std::max(a_px, b_px) + slack_px;
}

void line(cairo_t* cr, double x0, double y0, double x1, double y1) {
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
}
}  // namespace

double AxisScale::to_px(double value) const {
  const double t = log ? (std::log10(value) - std::log10(range.lo)) /
                             (std::log10(range.hi) - std::log10(range.lo))
                       : (value - range.lo) / (range.hi - range.lo);
  return px_at_lo + t * (px_at_hi - px_at_lo);
}

double widest_tick_label_px(cairo_t* cr, const std::vector<Tick>& ticks) {
  double widest_px = 0.0;
  for (const Tick& tick : ticks) {
    widest_px = std::max(widest_px, text_width_px(cr, tick.label, tick_label_style()));
  }
  return widest_px;
}

double y_axis_margin_px(cairo_t* cr, const std::vector<Tick>& ticks, bool with_label) {
  const double outer_padding_px = 12.0;
  double margin_px =
      kTickLength_px + kTickLabelGap_px + widest_tick_label_px(cr, ticks) + outer_padding_px;
  if (with_label) margin_px += kAxisLabelGap_px + axis_label_style().size_px;
  return margin_px;
}

double x_axis_margin_px(bool with_label) {
  const double outer_padding_px = 12.0;
  double margin_px =
      kTickLength_px + kTickLabelGap_px + tick_label_style().size_px + outer_padding_px;
  if (with_label) margin_px += kAxisLabelGap_px + axis_label_style().size_px;
  return margin_px;
}

void draw_grid(cairo_t* cr, const PixelRect& area, const AxisScale& x,
               const std::vector<Tick>& x_ticks, const AxisScale& y,
               const std::vector<Tick>& y_ticks) {
  cairo_save(cr);
  cairo_set_line_width(cr, 1.0);
  for (const bool major : {false, true}) {  // major lines on top of minor ones
    set_colour(cr, major ? kMajorGridColour : kMinorGridColour);
    for (const Tick& tick : x_ticks) {
      const double px = x.to_px(tick.value);
      if (tick.major != major || !inside(px, area.left_px, area.right_px())) continue;
      line(cr, crisp_px(px), area.top_px, crisp_px(px), area.bottom_px());
    }
    for (const Tick& tick : y_ticks) {
      const double px = y.to_px(tick.value);
      if (tick.major != major || !inside(px, area.top_px, area.bottom_px())) continue;
      line(cr, area.left_px, crisp_px(px), area.right_px(), crisp_px(px));
    }
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

void draw_frame(cairo_t* cr, const PixelRect& area) {
  cairo_save(cr);
  set_colour(cr, kFrameColour);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, crisp_px(area.left_px), crisp_px(area.top_px), std::round(area.width_px),
                  std::round(area.height_px));
  cairo_stroke(cr);
  cairo_restore(cr);
}

void draw_x_axis(cairo_t* cr, const PixelRect& area, const AxisScale& x,
                 const std::vector<Tick>& ticks, const std::string& label) {
  cairo_save(cr);
  set_colour(cr, kFrameColour);
  cairo_set_line_width(cr, 1.0);
  const double frame_px = crisp_px(area.bottom_px());
  for (const Tick& tick : ticks) {
    const double px = x.to_px(tick.value);
    if (!inside(px, area.left_px, area.right_px())) continue;
    const double length_px = tick.major ? kTickLength_px : kTickLength_px / 2.0;
    line(cr, crisp_px(px), frame_px, crisp_px(px), frame_px + length_px);
  }
  cairo_stroke(cr);
  const double labels_top_px = area.bottom_px() + kTickLength_px + kTickLabelGap_px;
  for (const Tick& tick : ticks) {
    const double px = x.to_px(tick.value);
    if (tick.label.empty() || !inside(px, area.left_px, area.right_px())) continue;
    draw_text(cr, tick.label, px, labels_top_px, HAlign::kCentre, VAlign::kTop, tick_label_style());
  }
  const double label_top_px = labels_top_px + tick_label_style().size_px + kAxisLabelGap_px;
  draw_text(cr, label, area.left_px + area.width_px / 2.0, label_top_px, HAlign::kCentre,
            VAlign::kTop, axis_label_style());
  cairo_restore(cr);
}

void draw_y_axis(cairo_t* cr, const PixelRect& area, const AxisScale& y,
                 const std::vector<Tick>& ticks, const std::string& label) {
  cairo_save(cr);
  set_colour(cr, kFrameColour);
  cairo_set_line_width(cr, 1.0);
  const double frame_px = crisp_px(area.left_px);
  for (const Tick& tick : ticks) {
    const double px = y.to_px(tick.value);
    if (!inside(px, area.top_px, area.bottom_px())) continue;
    const double length_px = tick.major ? kTickLength_px : kTickLength_px / 2.0;
    line(cr, frame_px - length_px, crisp_px(px), frame_px, crisp_px(px));
  }
  cairo_stroke(cr);
  const double labels_right_px = area.left_px - kTickLength_px - kTickLabelGap_px;
  for (const Tick& tick : ticks) {
    const double px = y.to_px(tick.value);
    if (tick.label.empty() || !inside(px, area.top_px, area.bottom_px())) continue;
    draw_text(cr, tick.label, labels_right_px, px, HAlign::kRight, VAlign::kMiddle,
              tick_label_style());
  }
  const double label_x_px = labels_right_px - widest_tick_label_px(cr, ticks) - kAxisLabelGap_px -
                            axis_label_style().size_px / 2.0;
  draw_text(cr, label, label_x_px, area.top_px + area.height_px / 2.0, HAlign::kCentre,
            VAlign::kMiddle, axis_label_style(), -kPi / 2.0);
  cairo_restore(cr);
}

void draw_title(cairo_t* cr, double canvas_width_px, const std::string& title) {
  const double side_margin_px = 16.0;
  const std::string shown = elide(cr, title, canvas_width_px - 2.0 * side_margin_px, title_style());
  draw_text(cr, shown, canvas_width_px / 2.0, kTitleBand_px / 2.0, HAlign::kCentre, VAlign::kMiddle,
            title_style());
}

}  // namespace dfcov::sim::plot_detail
