#include "output/plot_legend.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace dfcov::sim::plot_detail {

namespace {
constexpr double kPadding_px = 8.0;
constexpr double kRowHeight_px = 19.0;
constexpr double kSampleLength_px = 24.0;
constexpr double kSampleGap_px = 7.0;
constexpr double kSampleLineWidth_px = 2.5;

TextStyle legend_text_style() { return TextStyle{12.0, false, {0.1, 0.1, 0.1}, false}; }

std::string more_label(std::size_t hidden_count) {
  return "+ " + std::to_string(hidden_count) + " more";
}
}  // namespace

Legend::Legend(cairo_t* cr, std::vector<LegendEntry> entries, double max_label_width_px,
               std::size_t max_rows)
    : entries_(std::move(entries)) {
  if (entries_.empty()) return;
  max_rows = std::max<std::size_t>(max_rows, 1);
  if (entries_.size() > max_rows) {
    // One row goes to the "+ N more" line.
    const std::size_t kept = max_rows - 1;
    hidden_count_ = entries_.size() - kept;
    entries_.resize(kept);
  }
  double widest_px = 0.0;
  for (LegendEntry& entry : entries_) {
    entry.label = elide(cr, entry.label, max_label_width_px, legend_text_style());
    widest_px = std::max(widest_px, text_width_px(cr, entry.label, legend_text_style()));
  }
  if (hidden_count_ > 0) {
    widest_px =
        std::max(widest_px, text_width_px(cr, more_label(hidden_count_), legend_text_style()));
  }
  const std::size_t rows = entries_.size() + (hidden_count_ > 0 ? 1 : 0);
  width_px_ = 2.0 * kPadding_px + kSampleLength_px + kSampleGap_px + widest_px;
  height_px_ = 2.0 * kPadding_px + kRowHeight_px * static_cast<double>(rows);
}

std::size_t Legend::rows_fitting(double height_px) {
  const double rows = (height_px - 2.0 * kPadding_px) / kRowHeight_px;
  return rows >= 1.0 ? static_cast<std::size_t>(rows) : 1;
}

void Legend::draw(cairo_t* cr, double left_px, double top_px) const {
  if (empty()) return;
  cairo_save(cr);
  cairo_rectangle(cr, crisp_px(left_px), crisp_px(top_px), std::round(width_px_),
                  std::round(height_px_));
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.7, 0.7, 0.7);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);

  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_width(cr, kSampleLineWidth_px);
  double row_middle_px = top_px + kPadding_px + kRowHeight_px / 2.0;
  const double sample_left_px = left_px + kPadding_px;
  const double text_left_px = sample_left_px + kSampleLength_px + kSampleGap_px;
  for (const LegendEntry& entry : entries_) {
    set_colour(cr, entry.colour);
    cairo_move_to(cr, sample_left_px, row_middle_px);
    cairo_line_to(cr, sample_left_px + kSampleLength_px, row_middle_px);
    cairo_stroke(cr);
    draw_text(cr, entry.label, text_left_px, row_middle_px, HAlign::kLeft, VAlign::kMiddle,
              legend_text_style());
    row_middle_px += kRowHeight_px;
  }
  if (hidden_count_ > 0) {
    TextStyle faint = legend_text_style();
    faint.colour = Rgb{0.4, 0.4, 0.4};
    draw_text(cr, more_label(hidden_count_), text_left_px, row_middle_px, HAlign::kLeft,
              VAlign::kMiddle, faint);
  }
  cairo_restore(cr);
}

}  // namespace dfcov::sim::plot_detail
