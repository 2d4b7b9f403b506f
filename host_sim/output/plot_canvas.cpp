#include "output/plot_canvas.hpp"

#include <cerrno>
#include <cstring>

namespace dfcov::sim::plot_detail {

Canvas::Canvas(int width_px, int height_px)
    : width_px_(width_px),
      height_px_(height_px),
      surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_px, height_px)),
      cr_(cairo_create(surface_)) {
  cairo_set_antialias(cr_, CAIRO_ANTIALIAS_BEST);
  cairo_set_source_rgb(cr_, 1.0, 1.0, 1.0);
  cairo_paint(cr_);
}

Canvas::~Canvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

std::string Canvas::write_png(const std::string& path) const {
  // A failed drawing call leaves the context in an error state and draws nothing further;
  // report it rather than writing a silently incomplete picture.
  cairo_status_t status = cairo_status(cr_);
  if (status != CAIRO_STATUS_SUCCESS) {
    return "cannot draw PNG '" + path + "': " + cairo_status_to_string(status);
  }
  cairo_surface_flush(surface_);
  errno = 0;
  status = cairo_surface_write_to_png(surface_, path.c_str());
  if (status == CAIRO_STATUS_SUCCESS) return {};
  std::string message = "cannot write PNG '" + path + "': " + cairo_status_to_string(status);
  // cairo only says "error while writing to output stream"; fopen's errno says why.
  if (status == CAIRO_STATUS_WRITE_ERROR && errno != 0) {
    message += std::string(" (") + std::strerror(errno) + ")";
  }
  return message;
}

MeasuringContext::MeasuringContext()
    : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1)), cr_(cairo_create(surface_)) {}

MeasuringContext::~MeasuringContext() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

namespace {
void select_font(cairo_t* cr, const TextStyle& style) {
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL,
                         style.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, style.size_px);
}

// Offset from the anchor to the text origin (left end of the baseline).
void origin_offset(cairo_t* cr, const std::string& text, HAlign h, VAlign v, double* dx_px,
                   double* dy_px) {
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  // Aligning on each string's own ink would make "-0.5" and "10" sit at different heights;
  // the height of a capital is the same for every label.
  cairo_text_extents_t cap;
  cairo_text_extents(cr, "H", &cap);
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  const double cap_height = -cap.y_bearing;

  switch (h) {
    case HAlign::kLeft: *dx_px = 0.0; break;
    case HAlign::kCentre: *dx_px = -extents.x_advance / 2.0; break;
    case HAlign::kRight: *dx_px = -extents.x_advance; break;
  }
  switch (v) {
    case VAlign::kTop: *dy_px = cap_height; break;
    case VAlign::kMiddle: *dy_px = cap_height / 2.0; break;
    case VAlign::kBottom: *dy_px = -font.descent; break;
  }
}
}  // namespace

void set_colour(cairo_t* cr, const Rgb& colour, double alpha) {
  cairo_set_source_rgba(cr, colour.r, colour.g, colour.b, alpha);
}

double text_width_px(cairo_t* cr, const std::string& text, const TextStyle& style) {
  select_font(cr, style);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  return extents.x_advance;
}

PixelRect text_box(cairo_t* cr, const std::string& text, double x_px, double y_px, HAlign h,
                   VAlign v, const TextStyle& style) {
  select_font(cr, style);
  double dx_px = 0.0;
  double dy_px = 0.0;
  origin_offset(cr, text, h, v, &dx_px, &dy_px);
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  const double baseline_px = y_px + dy_px;
  return PixelRect{x_px + dx_px, baseline_px - font.ascent, extents.x_advance,
                   font.ascent + font.descent};
}

void draw_text(cairo_t* cr, const std::string& text, double x_px, double y_px, HAlign h, VAlign v,
               const TextStyle& style, double angle_rad) {
  if (text.empty()) return;
  cairo_save(cr);
  select_font(cr, style);
  double dx_px = 0.0;
  double dy_px = 0.0;
  origin_offset(cr, text, h, v, &dx_px, &dy_px);
  cairo_translate(cr, x_px, y_px);
  cairo_rotate(cr, angle_rad);
  cairo_move_to(cr, dx_px, dy_px);
  if (style.halo) {
    cairo_text_path(cr, text.c_str());
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
    cairo_set_line_width(cr, 3.0);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke_preserve(cr);
    set_colour(cr, style.colour);
    cairo_fill(cr);
  } else {
    set_colour(cr, style.colour);
    cairo_show_text(cr, text.c_str());
  }
  cairo_restore(cr);
}

std::string elide(cairo_t* cr, const std::string& text, double max_width_px,
                  const TextStyle& style) {
  if (text_width_px(cr, text, style) <= max_width_px) return text;
  const std::string ellipsis = "\u2026";
  std::string shortened = text;
  while (!shortened.empty()) {
    // Drop one whole character: its UTF-8 continuation bytes, then its lead byte.
    while (!shortened.empty() && (static_cast<unsigned char>(shortened.back()) & 0xC0U) == 0x80U) {
      shortened.pop_back();
    }
    if (!shortened.empty()) shortened.pop_back();
    if (text_width_px(cr, shortened + ellipsis, style) <= max_width_px) break;
  }
  return shortened + ellipsis;
}

}  // namespace dfcov::sim::plot_detail
