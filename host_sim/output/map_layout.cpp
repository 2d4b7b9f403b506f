#include "output/map_layout.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "output/colour.hpp"

namespace dfcov::sim::plot_detail {

namespace {
// The data area is scaled to fit this box, so a square arena gives a ~1000 px wide picture.
constexpr double kMaxAreaWidth_px = 700.0;
constexpr double kMaxAreaHeight_px = 620.0;
// Very elongated extents still get a readable colour bar.
constexpr double kMinColourBarHeight_px = 160.0;
constexpr double kColourBarGap_px = 24.0;
constexpr double kColourBarWidth_px = 18.0;
constexpr double kLegendGap_px = 20.0;
constexpr double kRightMargin_px = 20.0;
constexpr double kMaxLegendLabel_px = 180.0;
constexpr double kPxPerXTick = 110.0;
constexpr double kPxPerYTick = 70.0;
constexpr double kPxPerColourTick = 50.0;
constexpr double kMaxTitleWidth_px = 1400.0;

int target_ticks(double length_px, double px_per_tick) {
  return std::max(2, static_cast<int>(length_px / px_per_tick));
}

AxisRange colour_range(const MapPicture& picture) {
  return widen_if_degenerate(AxisRange{picture.colour_min, picture.colour_max});
}

std::optional<Legend> make_legend(cairo_t* measure, const MapPicture& picture, double height_px) {
  std::vector<LegendEntry> entries;
  for (std::size_t i = 0; i < picture.paths.size(); ++i) {
    if (!picture.paths[i].label.empty()) {
      entries.push_back(LegendEntry{picture.paths[i].label, palette_colour(i)});
    }
  }
  if (entries.empty()) return std::nullopt;
  return Legend(measure, std::move(entries), kMaxLegendLabel_px, Legend::rows_fitting(height_px));
}
}  // namespace

MapLayout map_layout(cairo_t* measure, const MapPicture& picture) {
  MapLayout layout;
  const Box& e = picture.extent;
  const double width_m = e.max_x_m - e.min_x_m;
  const double height_m = e.max_y_m - e.min_y_m;
  const double px_per_m = std::min(kMaxAreaWidth_px / width_m, kMaxAreaHeight_px / height_m);
  const double area_width_px = std::max(1.0, std::round(width_m * px_per_m));
  const double area_height_px = std::max(1.0, std::round(height_m * px_per_m));

  const AxisRange x_range{e.min_x_m, e.max_x_m};
  const AxisRange y_range{e.min_y_m, e.max_y_m};
  layout.y_ticks = linear_ticks(y_range, target_ticks(area_height_px, kPxPerYTick));
  layout.x_ticks = linear_ticks(x_range, target_ticks(area_width_px, kPxPerXTick));

  const double left_px = std::ceil(y_axis_margin_px(measure, layout.y_ticks, true));
  layout.area = PixelRect{left_px, kTitleBand_px, area_width_px, area_height_px};
  layout.x = AxisScale{x_range, layout.area.left_px, layout.area.right_px(), false};
  layout.y = AxisScale{y_range, layout.area.bottom_px(), layout.area.top_px, false};

  const double bar_height_px = std::max(area_height_px, kMinColourBarHeight_px);
  layout.colour_bar = PixelRect{layout.area.right_px() + kColourBarGap_px, layout.area.top_px,
                                kColourBarWidth_px, bar_height_px};
  const AxisRange colours = colour_range(picture);
  layout.colour =
      AxisScale{colours, layout.colour_bar.bottom_px(), layout.colour_bar.top_px, false};
  layout.colour_ticks = linear_ticks(colours, target_ticks(bar_height_px, kPxPerColourTick));
  const double colour_labels_right_px = layout.colour_bar.right_px() + kTickLength_px +
                                        kTickLabelGap_px +
                                        widest_tick_label_px(measure, layout.colour_ticks);
  double block_right_px = colour_labels_right_px;
  if (!picture.colour_label.empty()) {
    layout.colour_label_x_px =
        colour_labels_right_px + kAxisLabelGap_px + axis_label_style().size_px / 2.0;
    block_right_px = layout.colour_label_x_px + axis_label_style().size_px / 2.0;
  }

  const double content_height_px = std::max(area_height_px, bar_height_px);
  layout.legend = make_legend(measure, picture, content_height_px);
  if (layout.legend) {
    layout.legend_left_px = std::round(block_right_px + kLegendGap_px);
    block_right_px = layout.legend_left_px + layout.legend->width_px();
  }

  // A long title widens a small map's picture, up to a point; beyond it the title is elided.
  const double title_width_px =
      std::min(text_width_px(measure, picture.title, title_style()) + 32.0, kMaxTitleWidth_px);
  layout.width_px =
      static_cast<int>(std::ceil(std::max(block_right_px + kRightMargin_px, title_width_px)));
  layout.height_px =
      static_cast<int>(std::ceil(kTitleBand_px + content_height_px + x_axis_margin_px(true)));
  return layout;
}

}  // namespace dfcov::sim::plot_detail
