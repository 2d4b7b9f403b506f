#pragma once
// A white cairo image to draw a plot on, plus the text drawing every plot needs.
#include <cairo.h>

#include <cmath>
#include <string>

#include "output/colour.hpp"

namespace dfcov::sim::plot_detail {

struct PixelRect {
  double left_px = 0.0;
  double top_px = 0.0;
  double width_px = 0.0;
  double height_px = 0.0;

  double right_px() const { return left_px + width_px; }
  double bottom_px() const { return top_px + height_px; }
  bool intersects(const PixelRect& o) const {
    return left_px < o.right_px() && o.left_px < right_px() && top_px < o.bottom_px() &&
           o.top_px < bottom_px();
  }
};

// 1 px lines look sharp only when centred on a pixel, i.e. at n + ½.
inline double crisp_px(double px) { return std::floor(px) + 0.5; }

// Owns an opaque RGB image surface and its context; anti-aliasing on, background white.
class Canvas {
 public:
  Canvas(int width_px, int height_px);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() const { return cr_; }
  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }

  // "" on success, otherwise a message naming `path` and cairo's reason.
  std::string write_png(const std::string& path) const;

 private:
  int width_px_;
  int height_px_;
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

// A 1 × 1 context for measuring text before the picture size is known.
class MeasuringContext {
 public:
  MeasuringContext();
  ~MeasuringContext();
  MeasuringContext(const MeasuringContext&) = delete;
  MeasuringContext& operator=(const MeasuringContext&) = delete;
  cairo_t* cr() const { return cr_; }

 private:
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

enum class HAlign { kLeft, kCentre, kRight };
enum class VAlign { kTop, kMiddle, kBottom };  // by the height of digits and capitals

struct TextStyle {
  double size_px = 13.0;
  bool bold = false;
  Rgb colour{0.1, 0.1, 0.1};
  bool halo = false;  // white outline so the text stays readable over lines and colour maps
};

void set_colour(cairo_t* cr, const Rgb& colour, double alpha = 1.0);

double text_width_px(cairo_t* cr, const std::string& text, const TextStyle& style);

// Box the text would occupy when drawn at (x, y) with this alignment (unrotated).
PixelRect text_box(cairo_t* cr, const std::string& text, double x_px, double y_px, HAlign h,
                   VAlign v, const TextStyle& style);

// Draws `text` anchored at (x, y); with angle_rad the anchor stays fixed and the text turns
// about it (−π/2 reads bottom to top, as a y axis label does).
void draw_text(cairo_t* cr, const std::string& text, double x_px, double y_px, HAlign h, VAlign v,
               const TextStyle& style, double angle_rad = 0.0);

// `text` shortened with a trailing ellipsis so that it fits in max_width_px.
std::string elide(cairo_t* cr, const std::string& text, double max_width_px,
                  const TextStyle& style);

}  // namespace dfcov::sim::plot_detail
