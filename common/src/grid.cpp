#include "dfcov/common/grid.hpp"

#include <cmath>

namespace dfcov {

namespace {
// ⌈x⌉ and ⌊x⌋ + 1 clamped to [0, hi], as integers, without a library call (every ADF raster
// asks for a window, several times a tick): x is compared with the bounds first, NaN included,
// so the truncating conversion is defined and, for x > 0, is the floor.
std::int32_t ceil_index(double x, std::int32_t hi) {
  if (!(x > 0.0)) return 0;
  if (x > hi) return hi;
  const auto t = static_cast<std::int32_t>(x);
  return x > t ? t + 1 : t;
}
std::int32_t floor_index_after(double x, std::int32_t hi) {
  if (!(x >= 0.0)) return 0;
  if (x >= hi) return hi;
  return static_cast<std::int32_t>(x) + 1;
}
}  // namespace

CellWindow GridSpec::window_of(const Box& box) const {
  // Centre of column c is origin + (c + ½)·cell; a centre lies in [min, max] when
  // c ∈ [(min − origin)/cell − ½, (max − origin)/cell − ½].
  CellWindow w;
  w.col_begin = ceil_index((box.min_x_m - origin_x_m) / cell_m - 0.5, cols);
  w.col_end = floor_index_after((box.max_x_m - origin_x_m) / cell_m - 0.5, cols);
  w.row_begin = ceil_index((box.min_y_m - origin_y_m) / cell_m - 0.5, rows);
  w.row_end = floor_index_after((box.max_y_m - origin_y_m) / cell_m - 0.5, rows);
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
