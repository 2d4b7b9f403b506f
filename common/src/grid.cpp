#include "dfcov/common/grid.hpp"

#include <cmath>

namespace dfcov {

namespace {
std::int32_t clamp_index(double value, std::int32_t lo, std::int32_t hi) {
  if (!(value > lo)) return lo;  // also catches NaN
  if (value > hi) return hi;
  return static_cast<std::int32_t>(value);
}
}  // namespace

CellWindow GridSpec::window_of(const Box& box) const {
  // Centre of column c is origin + (c + ½)·cell; a centre lies in [min, max] when
  // c ∈ [(min − origin)/cell − ½, (max − origin)/cell − ½].
  const double first_col = std::ceil((box.min_x_m - origin_x_m) / cell_m - 0.5);
  const double last_col = std::floor((box.max_x_m - origin_x_m) / cell_m - 0.5);
  const double first_row = std::ceil((box.min_y_m - origin_y_m) / cell_m - 0.5);
  const double last_row = std::floor((box.max_y_m - origin_y_m) / cell_m - 0.5);
  CellWindow w;
  w.col_begin = clamp_index(first_col, 0, cols);
  w.col_end = clamp_index(last_col + 1.0, 0, cols);
  w.row_begin = clamp_index(first_row, 0, rows);
  w.row_end = clamp_index(last_row + 1.0, 0, rows);
  return w;
}

Status GridSpec::validate(std::size_t max_cells) const {
  if (!std::isfinite(origin_x_m) || !std::isfinite(origin_y_m) || !std::isfinite(cell_m)) {
    return Status::not_finite;
  }
  if (cell_m <= 0.0 || cols <= 0 || rows <= 0) return Status::invalid_argument;
  if (cell_count() > max_cells) return Status::capacity_exceeded;
  return Status::ok;
}

}  // namespace dfcov
