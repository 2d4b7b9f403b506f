#include "dfcov/common/geometry.hpp"
#include "output/colour.hpp"
#include "output/map_parts.hpp"

namespace dfcov::sim::plot_detail {

void draw_colour_bar(cairo_t* cr, const std::string& label, const MapLayout& layout) {
  const PixelRect& bar = layout.colour_bar;
  cairo_save(cr);
  // cairo interpolates linearly between stops, just as viridis() does between its table
  // entries, so enough stops reproduce the map exactly.
  cairo_pattern_t* gradient = cairo_pattern_create_linear(0.0, bar.bottom_px(), 0.0, bar.top_px);
  const int stops = 64;
  for (int i = 0; i <= stops; ++i) {
    const double t = static_cast<double>(i) / stops;
    const Rgb c = viridis(t);
    cairo_pattern_add_color_stop_rgb(gradient, t, c.r, c.g, c.b);
  }
  cairo_rectangle(cr, bar.left_px, bar.top_px, bar.width_px, bar.height_px);
  cairo_set_source(cr, gradient);
  cairo_fill(cr);
  cairo_pattern_destroy(gradient);
  draw_frame(cr, bar);

  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1.0);
  const double frame_px = crisp_px(bar.right_px());
  for (const Tick& tick : layout.colour_ticks) {
    const double y_px = crisp_px(layout.colour.to_px(tick.value));
    cairo_move_to(cr, frame_px, y_px);
    cairo_line_to(cr, frame_px + kTickLength_px, y_px);
  }
  cairo_stroke(cr);
  const double labels_left_px = bar.right_px() + kTickLength_px + kTickLabelGap_px;
  for (const Tick& tick : layout.colour_ticks) {
    draw_text(cr, tick.label, labels_left_px, layout.colour.to_px(tick.value), HAlign::kLeft,
              VAlign::kMiddle, tick_label_style());
  }
  // Reads bottom to top like the y axis label; kMiddle puts the text's vertical centre on
  // colour_label_x_px.
  draw_text(cr, label, layout.colour_label_x_px, bar.top_px + bar.height_px / 2.0, HAlign::kCentre,
            VAlign::kMiddle, axis_label_style(), -kPi / 2.0);
  cairo_restore(cr);
}

}  // namespace dfcov::sim::plot_detail
