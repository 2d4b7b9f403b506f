// write_map_png: checks the input, lays the picture out, draws it.
#include <cmath>
#include <cstddef>
#include <string>

#include "output/map_layout.hpp"
#include "output/map_parts.hpp"
#include "output/plot.hpp"
#include "output/plot_canvas.hpp"

namespace dfcov::sim {

namespace {
// cairo image surfaces cannot be larger than this in either direction.
constexpr int kMaxCairoDimension_px = 32767;

std::string check_input(const std::string& path, const MapPicture& p) {
  const std::string prefix = "cannot draw map '" + path + "': ";
  const std::string size = std::to_string(p.cols) + " × " + std::to_string(p.rows);
  if (p.cols <= 0 || p.rows <= 0) return prefix + "grid size " + size + " is not positive";
  if (p.cols > kMaxCairoDimension_px || p.rows > kMaxCairoDimension_px) {
    return prefix + "grid size " + size + " exceeds cairo's limit of " +
           std::to_string(kMaxCairoDimension_px);
  }
  const std::size_t cells = static_cast<std::size_t>(p.cols) * static_cast<std::size_t>(p.rows);
  if (p.values.size() != cells) {
    return prefix + "grid size " + size + " needs " + std::to_string(cells) + " values, got " +
           std::to_string(p.values.size());
  }
  const Box& e = p.extent;
  if (!std::isfinite(e.min_x_m) || !std::isfinite(e.max_x_m) || !std::isfinite(e.min_y_m) ||
      !std::isfinite(e.max_y_m)) {
    return prefix + "extent is not finite";
  }
  if (!(e.max_x_m > e.min_x_m) || !(e.max_y_m > e.min_y_m) ||
      !std::isfinite(e.max_x_m - e.min_x_m) || !std::isfinite(e.max_y_m - e.min_y_m)) {
    return prefix + "extent has no area (or too large an area)";
  }
  if (!std::isfinite(p.colour_min) || !std::isfinite(p.colour_max) || p.colour_max < p.colour_min) {
    return prefix + "colour range [" + std::to_string(p.colour_min) + ", " +
           std::to_string(p.colour_max) + "] is not a finite, ordered range";
  }
  return {};
}
}  // namespace

std::string write_map_png(const std::string& path, const MapPicture& picture) {
  if (std::string error = check_input(path, picture); !error.empty()) return error;
  plot_detail::MapLayout layout;
  {
    const plot_detail::MeasuringContext measure;
    layout = plot_detail::map_layout(measure.cr(), picture);
  }
  plot_detail::Canvas canvas(layout.width_px, layout.height_px);
  cairo_t* cr = canvas.cr();
  plot_detail::draw_heatmap(cr, picture, layout);
  plot_detail::draw_areas(cr, picture, layout);
  plot_detail::draw_paths(cr, picture, layout);
  plot_detail::draw_markers(cr, picture, layout);
  plot_detail::draw_frame(cr, layout.area);
  plot_detail::draw_x_axis(cr, layout.area, layout.x, layout.x_ticks, "x [m]");
  plot_detail::draw_y_axis(cr, layout.area, layout.y, layout.y_ticks, "y [m]");
  plot_detail::draw_colour_bar(cr, picture.colour_label, layout);
  if (layout.legend) layout.legend->draw(cr, layout.legend_left_px, layout.area.top_px);
  plot_detail::draw_title(cr, canvas.width_px(), picture.title);
  return canvas.write_png(path);
}

}  // namespace dfcov::sim
