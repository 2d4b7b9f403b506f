#include <cstddef>

#include "output/colour.hpp"
#include "output/map_parts.hpp"
#include "output/plot_canvas.hpp"

namespace dfcov::sim::plot_detail {

namespace {
const Rgb kStaticFill{0.35, 0.35, 0.35};
const Rgb kMovingFill{0.62, 0.62, 0.62};
const Rgb kEdge{0.1, 0.1, 0.1};
constexpr double kEdgeWidth_px = 1.2;
constexpr double kDash_px[] = {4.0, 3.0};
}  // namespace

void draw_areas(cairo_t* cr, const MapPicture& picture, const MapLayout& layout) {
  cairo_save(cr);
  cairo_rectangle(cr, layout.area.left_px, layout.area.top_px, layout.area.width_px, layout.area.height_px);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const MapArea& area : picture.areas) {
    if (area.outline.size() < 3) continue;
    for (std::size_t k = 0; k < area.outline.size(); ++k) {
      const double x = layout.x.to_px(area.outline[k].x());
      const double y = layout.y.to_px(area.outline[k].y());
      if (k == 0) {
        cairo_move_to(cr, x, y);
      } else {
        cairo_line_to(cr, x, y);
      }
    }
    cairo_close_path(cr);
    // Opaque for static obstacles: nothing under them can be covered. A moving one lets the
    // field show through, since it only passes.
    set_colour(cr, area.moving ? kMovingFill : kStaticFill, area.moving ? 0.75 : 1.0);
    cairo_fill_preserve(cr);
    set_colour(cr, kEdge);
    cairo_set_line_width(cr, kEdgeWidth_px);
    cairo_set_dash(cr, kDash_px, area.moving ? 2 : 0, 0.0);
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

}  // namespace dfcov::sim::plot_detail
