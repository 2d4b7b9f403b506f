#include <cmath>
#include <cstddef>
#include <vector>

#include "dfcov/common/geometry.hpp"
#include "output/colour.hpp"
#include "output/map_parts.hpp"

namespace dfcov::sim::plot_detail {

namespace {
constexpr double kPathWidth_px = 2.0;
constexpr double kHaloWidth_px = 4.5;  // white under-stroke: paths stay visible on any colour
constexpr double kMarkerRadius_px = 5.0;
constexpr double kHeadingLength_px = 16.0;
constexpr double kLabelOffset_px = 9.0;
const Rgb kOutlineColour{0.1, 0.1, 0.1};

struct PixelPoint {
  double x_px;
  double y_px;
};

PixelPoint to_px(const MapLayout& layout, double x_m, double y_m) {
  return PixelPoint{layout.x.to_px(x_m), layout.y.to_px(y_m)};
}

void clip_to_area(cairo_t* cr, const PixelRect& area) {
  cairo_rectangle(cr, area.left_px, area.top_px, area.width_px, area.height_px);
  cairo_clip(cr);
}

// Adds the path to cr as runs of finite points; returns the lone points, which a stroke
// would not show.
std::vector<PixelPoint> add_path(cairo_t* cr, const MapPath& path, const MapLayout& layout) {
  std::vector<PixelPoint> lone_points;
  std::size_t run_length = 0;
  PixelPoint last{0.0, 0.0};
  for (std::size_t i = 0; i <= path.points.size(); ++i) {
    const bool usable = i < path.points.size() && is_finite(path.points[i]);
    if (!usable) {
      if (run_length == 1) lone_points.push_back(last);
      run_length = 0;
      continue;
    }
    last = to_px(layout, path.points[i].x(), path.points[i].y());
    if (run_length == 0) {
      cairo_move_to(cr, last.x_px, last.y_px);
    } else {
      cairo_line_to(cr, last.x_px, last.y_px);
    }
    ++run_length;
  }
  return lone_points;
}

PixelPoint heading_tip(const PixelPoint& centre, double theta_rad) {
  // Screen y grows downwards, world y upwards.
  return PixelPoint{centre.x_px + kHeadingLength_px * std::cos(theta_rad),
                    centre.y_px - kHeadingLength_px * std::sin(theta_rad)};
}

PixelRect square_around(const PixelPoint& p, double half_px) {
  return PixelRect{p.x_px - half_px, p.y_px - half_px, 2.0 * half_px, 2.0 * half_px};
}

bool inside(const PixelRect& outer, const PixelRect& r) {
  return r.left_px >= outer.left_px && r.right_px() <= outer.right_px() &&
         r.top_px >= outer.top_px && r.bottom_px() <= outer.bottom_px();
}

struct LabelSpot {
  double dx_px;
  double dy_px;
  HAlign h;
  VAlign v;
};

// Tries spots around the dot, preferring the one opposite the heading tick, and takes the
// first that stays inside the map and clear of other labels, dots and heading ticks.
PixelRect place_label(cairo_t* cr, const std::string& text, const PixelPoint& centre,
                      double theta_rad, const TextStyle& style, const PixelRect& area,
                      const std::vector<PixelRect>& obstacles, HAlign* h, VAlign* v,
                      PixelPoint* anchor) {
  const double d = kLabelOffset_px;
  const LabelSpot right{d, 0.0, HAlign::kLeft, VAlign::kMiddle};
  const LabelSpot left{-d, 0.0, HAlign::kRight, VAlign::kMiddle};
  const LabelSpot above{0.0, -d, HAlign::kCentre, VAlign::kBottom};
  const LabelSpot below{0.0, d, HAlign::kCentre, VAlign::kTop};
  const LabelSpot above_right{d * 0.7, -d * 0.7, HAlign::kLeft, VAlign::kBottom};
  const LabelSpot below_right{d * 0.7, d * 0.7, HAlign::kLeft, VAlign::kTop};
  const LabelSpot above_left{-d * 0.7, -d * 0.7, HAlign::kRight, VAlign::kBottom};
  const LabelSpot below_left{-d * 0.7, d * 0.7, HAlign::kRight, VAlign::kTop};
  const bool heading_right = std::cos(theta_rad) > 0.0;
  const std::vector<LabelSpot> spots =
      heading_right ? std::vector<LabelSpot>{left,  above_left, below_left,  above,
                                             below, right,      above_right, below_right}
                    : std::vector<LabelSpot>{right, above_right, below_right, above,
                                             below, left,        above_left,  below_left};
  PixelRect best{};
  int best_conflicts = -1;
  for (const LabelSpot& s : spots) {
    const PixelPoint a{centre.x_px + s.dx_px, centre.y_px + s.dy_px};
    const PixelRect box = text_box(cr, text, a.x_px, a.y_px, s.h, s.v, style);
    int conflicts = inside(area, box) ? 0 : 1;
    for (const PixelRect& o : obstacles) conflicts += box.intersects(o) ? 1 : 0;
    if (best_conflicts < 0 || conflicts < best_conflicts) {
      best_conflicts = conflicts;
      best = box;
      *h = s.h;
      *v = s.v;
      *anchor = a;
    }
    if (conflicts == 0) break;
  }
  return best;
}
}  // namespace

void draw_paths(cairo_t* cr, const MapPicture& picture, const MapLayout& layout) {
  cairo_save(cr);
  clip_to_area(cr, layout.area);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (std::size_t i = 0; i < picture.paths.size(); ++i) {
    const std::vector<PixelPoint> lone = add_path(cr, picture.paths[i], layout);
    for (const PixelPoint& p : lone) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, p.x_px, p.y_px, kPathWidth_px / 2.0, 0.0, 2.0 * kPi);
    }
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.6);
    cairo_set_line_width(cr, kHaloWidth_px);
    cairo_stroke_preserve(cr);
    set_colour(cr, palette_colour(i));
    cairo_set_line_width(cr, kPathWidth_px);
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

void draw_markers(cairo_t* cr, const MapPicture& picture, const MapLayout& layout) {
  struct Shown {
    std::size_t index;
    PixelPoint centre;
  };
  std::vector<Shown> shown;
  std::vector<PixelRect> obstacles;  // dots and heading tips that labels must not cover
  for (std::size_t i = 0; i < picture.markers.size(); ++i) {
    const Pose& pose = picture.markers[i].pose;
    if (!is_finite(pose)) continue;
    const PixelPoint c = to_px(layout, pose.x_m, pose.y_m);
    if (!layout.area.intersects(square_around(c, kMarkerRadius_px))) continue;
    shown.push_back(Shown{i, c});
    obstacles.push_back(square_around(c, kMarkerRadius_px + 1.0));
    const PixelPoint tip = heading_tip(c, pose.theta_rad);
    const PixelPoint mid{(c.x_px + tip.x_px) / 2.0, (c.y_px + tip.y_px) / 2.0};
    obstacles.push_back(square_around(tip, 3.0));
    obstacles.push_back(square_around(mid, 3.0));
  }

  cairo_save(cr);
  clip_to_area(cr, layout.area);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const Shown& s : shown) {
    // The marker's palette colour matches path s.index, so an agent listed at the same index
    // in both lists gets a dot the colour of its trail.
    const PixelPoint tip = heading_tip(s.centre, picture.markers[s.index].pose.theta_rad);
    cairo_move_to(cr, s.centre.x_px, s.centre.y_px);
    cairo_line_to(cr, tip.x_px, tip.y_px);
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.8);
    cairo_set_line_width(cr, 4.5);
    cairo_stroke_preserve(cr);
    set_colour(cr, kOutlineColour);
    cairo_set_line_width(cr, 2.0);
    cairo_stroke(cr);

    cairo_arc(cr, s.centre.x_px, s.centre.y_px, kMarkerRadius_px, 0.0, 2.0 * kPi);
    set_colour(cr, palette_colour(s.index));
    cairo_fill_preserve(cr);
    set_colour(cr, kOutlineColour);
    cairo_set_line_width(cr, 1.2);
    cairo_stroke(cr);
  }
  cairo_restore(cr);

  const TextStyle style{12.0, false, kOutlineColour, true};
  for (const Shown& s : shown) {
    const MapMarker& marker = picture.markers[s.index];
    if (marker.label.empty()) continue;
    HAlign h = HAlign::kLeft;
    VAlign v = VAlign::kMiddle;
    PixelPoint anchor = s.centre;
    const PixelRect box = place_label(cr, marker.label, s.centre, marker.pose.theta_rad, style,
                                      layout.area, obstacles, &h, &v, &anchor);
    obstacles.push_back(box);
    draw_text(cr, marker.label, anchor.x_px, anchor.y_px, h, v, style);
  }
}

}  // namespace dfcov::sim::plot_detail
