#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "output/colour.hpp"
#include "output/map_parts.hpp"

namespace dfcov::sim::plot_detail {

namespace {
const Rgb kNoDataColour{0.78, 0.78, 0.78};

std::uint32_t pack_rgb24(const Rgb& c) {
  const auto byte = [](double v) { return static_cast<std::uint32_t>(v * 255.0 + 0.5) & 0xFFU; };
  return (byte(c.r) << 16U) | (byte(c.g) << 8U) | byte(c.b);
}
}  // namespace

Rgb heatmap_colour(double value, const AxisRange& colour_range) {
  if (std::isnan(value)) return kNoDataColour;
  return viridis((value - colour_range.lo) / (colour_range.hi - colour_range.lo));
}

void draw_heatmap(cairo_t* cr, const MapPicture& picture, const MapLayout& layout) {
  // One image pixel per cell, scaled up by cairo: far fewer drawing calls than one
  // rectangle per cell, and no hairline seams between neighbouring cells.
  cairo_surface_t* cells =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, picture.cols, picture.rows);
  cairo_surface_flush(cells);
  unsigned char* data = cairo_image_surface_get_data(cells);
  if (data == nullptr) {  // creation failed; the error shows up in the context below
    cairo_set_source_surface(cr, cells, 0.0, 0.0);
    cairo_surface_destroy(cells);
    return;
  }
  const int stride_bytes = cairo_image_surface_get_stride(cells);
  const auto cols = static_cast<std::size_t>(picture.cols);
  for (int row = 0; row < picture.rows; ++row) {
    // Grid row 0 is the bottom (min y); image row 0 is the top.
    unsigned char* line = data + static_cast<std::ptrdiff_t>(picture.rows - 1 - row) * stride_bytes;
    for (std::size_t col = 0; col < cols; ++col) {
      const double value = picture.values[static_cast<std::size_t>(row) * cols + col];
      const std::uint32_t pixel = pack_rgb24(heatmap_colour(value, layout.colour.range));
      std::memcpy(line + col * sizeof pixel, &pixel, sizeof pixel);
    }
  }
  cairo_surface_mark_dirty(cells);

  cairo_save(cr);
  const PixelRect& area = layout.area;
  cairo_rectangle(cr, area.left_px, area.top_px, area.width_px, area.height_px);
  cairo_clip(cr);
  cairo_translate(cr, area.left_px, area.top_px);
  const double cell_width_px = area.width_px / picture.cols;
  const double cell_height_px = area.height_px / picture.rows;
  cairo_scale(cr, cell_width_px, cell_height_px);
  cairo_set_source_surface(cr, cells, 0.0, 0.0);
  cairo_pattern_t* pattern = cairo_get_source(cr);
  // Cells larger than a pixel stay crisp squares; a grid finer than the picture is averaged.
  const bool magnifying = cell_width_px >= 1.0 && cell_height_px >= 1.0;
  cairo_pattern_set_filter(pattern, magnifying ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_GOOD);
  cairo_pattern_set_extend(pattern, CAIRO_EXTEND_PAD);  // no fade to transparent at edges
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(cells);
}

}  // namespace dfcov::sim::plot_detail
