// write_line_plot_png: checks the input, lays the plot out, draws it.
#include <cmath>
#include <string>
#include <vector>

#include "output/colour.hpp"
#include "output/line_plot_layout.hpp"
#include "output/plot.hpp"
#include "output/plot_axes.hpp"
#include "output/plot_canvas.hpp"

namespace dfcov::sim {

namespace {
using plot_detail::Canvas;
using plot_detail::HAlign;
using plot_detail::LinePlotLayout;
using plot_detail::PixelRect;
using plot_detail::Rgb;
using plot_detail::TextStyle;
using plot_detail::VAlign;

constexpr double kLineWidth_px = 2.0;
constexpr double kThinLineWidth_px = 1.0;
const Rgb kReferenceColour{0.3, 0.3, 0.3};
const Rgb kNoteColour{0.45, 0.45, 0.45};

std::string check_input(const std::string& path, const LinePlot& plot) {
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const PlotSeries& s = plot.series[i];
    if (s.x.size() != s.y.size()) {
      return "cannot plot '" + path + "': series " + std::to_string(i) +
             (s.label.empty() ? std::string() : " (\"" + s.label + "\")") + " has " +
             std::to_string(s.x.size()) + " x values but " + std::to_string(s.y.size()) +
             " y values";
    }
  }
  return {};
}

void clip_to(cairo_t* cr, const PixelRect& area) {
  cairo_rectangle(cr, area.left_px, area.top_px, area.width_px, area.height_px);
  cairo_clip(cr);
}

void draw_reference_lines(cairo_t* cr, const LinePlot& plot, const LinePlotLayout& layout) {
  cairo_save(cr);
  clip_to(cr, layout.area);
  plot_detail::set_colour(cr, kReferenceColour);
  cairo_set_line_width(cr, 1.2);
  const double dash_px[] = {6.0, 4.0};
  cairo_set_dash(cr, dash_px, 2, 0.0);
  for (const HorizontalLine& line : plot.reference_lines) {
    if (!plot_detail::is_plottable(0.0, line.y, plot.log_y)) continue;
    const double y_px = layout.y.to_px(line.y);
    cairo_move_to(cr, layout.area.left_px, y_px);
    cairo_line_to(cr, layout.area.right_px(), y_px);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

// Labels go at the right end of their line, above it, unless that crosses another reference
// line or label or leaves the data area: then below, then at the left end.
void draw_reference_labels(cairo_t* cr, const LinePlot& plot, const LinePlotLayout& layout) {
  TextStyle style{12.0, false, kReferenceColour, true};
  const double inset_px = 6.0;
  const double gap_px = 3.0;
  std::vector<PixelRect> line_bands;
  for (const HorizontalLine& line : plot.reference_lines) {
    const double y_px = plot_detail::is_plottable(0.0, line.y, plot.log_y)
                            ? layout.y.to_px(line.y)
                            : -1e6;  // not drawn, so nothing to avoid
    line_bands.push_back(PixelRect{layout.area.left_px, y_px - 1.0, layout.area.width_px, 2.0});
  }
  std::vector<PixelRect> placed;
  for (std::size_t i = 0; i < plot.reference_lines.size(); ++i) {
    const HorizontalLine& line = plot.reference_lines[i];
    if (line.label.empty() || !plot_detail::is_plottable(0.0, line.y, plot.log_y)) continue;
    const double y_px = layout.y.to_px(line.y);
    std::vector<PixelRect> obstacles = placed;
    for (std::size_t j = 0; j < line_bands.size(); ++j) {
      if (j != i) obstacles.push_back(line_bands[j]);
    }
    const double right_px = layout.area.right_px() - inset_px;
    const double left_px = layout.area.left_px + inset_px;
    struct Candidate {
      double x_px;
      double y_px;
      HAlign h;
      VAlign v;
    };
    const Candidate candidates[] = {
        {right_px, y_px - gap_px, HAlign::kRight, VAlign::kBottom},
        {right_px, y_px + gap_px, HAlign::kRight, VAlign::kTop},
        {left_px, y_px - gap_px, HAlign::kLeft, VAlign::kBottom},
        {left_px, y_px + gap_px, HAlign::kLeft, VAlign::kTop},
    };
    const Candidate* chosen = &candidates[0];
    for (const Candidate& c : candidates) {
      const PixelRect box = plot_detail::text_box(cr, line.label, c.x_px, c.y_px, c.h, c.v, style);
      const bool fits =
          box.top_px >= layout.area.top_px && box.bottom_px() <= layout.area.bottom_px();
      bool collides = false;
      for (const PixelRect& other : obstacles) collides = collides || box.intersects(other);
      if (fits && !collides) {
        chosen = &c;
        break;
      }
    }
    placed.push_back(plot_detail::text_box(cr, line.label, chosen->x_px, chosen->y_px, chosen->h,
                                           chosen->v, style));
    plot_detail::draw_text(cr, line.label, chosen->x_px, chosen->y_px, chosen->h, chosen->v, style);
  }
}

// Non-plottable points (NaN, ±inf, y ≤ 0 on a log axis) break the line; a point left alone
// between two breaks is drawn as a dot so it does not vanish.
void draw_series(cairo_t* cr, const PlotSeries& s, const Rgb& colour, double width_px,
                 const LinePlotLayout& layout, bool log_y) {
  cairo_save(cr);
  plot_detail::set_colour(cr, colour);
  cairo_set_line_width(cr, width_px);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  std::size_t run_length = 0;
  double last_x_px = 0.0;
  double last_y_px = 0.0;
  const auto finish_run = [&]() {
    if (run_length == 1) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, last_x_px, last_y_px, width_px, 0.0, 2.0 * kPi);
      cairo_fill(cr);
    } else if (run_length > 1) {
      cairo_stroke(cr);
    }
    run_length = 0;
  };
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!plot_detail::is_plottable(s.x[i], s.y[i], log_y)) {
      finish_run();
      continue;
    }
    last_x_px = layout.x.to_px(s.x[i]);
    last_y_px = layout.y.to_px(s.y[i]);
    if (run_length == 0) {
      cairo_move_to(cr, last_x_px, last_y_px);
    } else {
      cairo_line_to(cr, last_x_px, last_y_px);
    }
    ++run_length;
  }
  finish_run();
  cairo_restore(cr);
}

void draw_corner_note(cairo_t* cr, const PixelRect& area, const std::string& note) {
  const TextStyle style{12.0, false, kNoteColour, true};
  plot_detail::draw_text(cr, note, area.right_px() - 8.0, area.top_px + 8.0, HAlign::kRight,
                         VAlign::kTop, style);
}

void draw_no_data(cairo_t* cr, const PixelRect& area) {
  const TextStyle style{16.0, false, kNoteColour, false};
  plot_detail::draw_text(cr, "no data", area.left_px + area.width_px / 2.0,
                         area.top_px + area.height_px / 2.0, HAlign::kCentre, VAlign::kMiddle,
                         style);
}
}  // namespace

std::string write_line_plot_png(const std::string& path, const LinePlot& plot) {
  if (std::string error = check_input(path, plot); !error.empty()) return error;
  Canvas canvas(plot_detail::kLinePlotWidth_px, plot_detail::kLinePlotHeight_px);
  cairo_t* cr = canvas.cr();
  const LinePlotLayout layout = plot_detail::line_plot_layout(cr, plot);
  if (!std::isfinite(layout.x.range.hi - layout.x.range.lo) ||
      !std::isfinite(layout.y.range.hi - layout.y.range.lo)) {
    return "cannot plot '" + path + "': values span more than a double can hold";
  }

  plot_detail::draw_grid(cr, layout.area, layout.x, layout.x_ticks, layout.y, layout.y_ticks);
  draw_reference_lines(cr, plot, layout);
  cairo_save(cr);
  clip_to(cr, layout.area);
  const double width_px = layout.thin_lines ? kThinLineWidth_px : kLineWidth_px;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    draw_series(cr, plot.series[i], plot_detail::palette_colour(i), width_px, layout, plot.log_y);
  }
  cairo_restore(cr);
  plot_detail::draw_frame(cr, layout.area);
  plot_detail::draw_x_axis(cr, layout.area, layout.x, layout.x_ticks, plot.x_label);
  plot_detail::draw_y_axis(cr, layout.area, layout.y, layout.y_ticks, plot.y_label);
  draw_reference_labels(cr, plot, layout);
  if (layout.legend) {
    layout.legend->draw(cr, layout.legend_left_px, layout.area.top_px);
  }
  if (!layout.has_data) {
    draw_no_data(cr, layout.area);
  } else if (!layout.legend && plot.series.size() > plot_detail::kMaxLegendSeries) {
    draw_corner_note(cr, layout.area, std::to_string(plot.series.size()) + " series");
  }
  plot_detail::draw_title(cr, canvas.width_px(), plot.title);
  return canvas.write_png(path);
}

}  // namespace dfcov::sim
