#pragma once
// A boxed list of coloured line samples with their labels.
#include <cairo.h>

#include <cstddef>
#include <string>
#include <vector>

#include "output/colour.hpp"
#include "output/plot_canvas.hpp"

namespace dfcov::sim::plot_detail {

struct LegendEntry {
  std::string label;
  Rgb colour;
};

// Measured once, at construction, so that a layout can reserve room before drawing.
class Legend {
 public:
  // Labels wider than max_label_width_px are shortened; entries beyond max_rows are
  // summarised as "+ N more" so the box never runs off the picture.
  Legend(cairo_t* cr, std::vector<LegendEntry> entries, double max_label_width_px,
         std::size_t max_rows);

  bool empty() const { return entries_.empty(); }
  double width_px() const { return width_px_; }
  double height_px() const { return height_px_; }

  void draw(cairo_t* cr, double left_px, double top_px) const;

  // Rows that fit into height_px.
  static std::size_t rows_fitting(double height_px);

 private:
  std::vector<LegendEntry> entries_;
  std::size_t hidden_count_ = 0;
  double width_px_ = 0.0;
  double height_px_ = 0.0;
};

}  // namespace dfcov::sim::plot_detail
