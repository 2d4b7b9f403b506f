#pragma once
// A rectangular grid of square cells laid over the operational area. The capacity of the
// storage that uses it is fixed at compile time; the grid chosen at run time must fit inside.
#include <cstddef>
#include <cstdint>

#include "dfcov/common/geometry.hpp"
#include "dfcov/common/status.hpp"

namespace dfcov {

// Inclusive-exclusive range of cells: columns [col_begin, col_end), rows [row_begin, row_end).
struct CellWindow {
  std::int32_t col_begin = 0;
  std::int32_t col_end = 0;
  std::int32_t row_begin = 0;
  std::int32_t row_end = 0;

  bool empty() const { return col_begin >= col_end || row_begin >= row_end; }
  bool same_cells(const CellWindow& o) const {
    return col_begin == o.col_begin && col_end == o.col_end && row_begin == o.row_begin && row_end == o.row_end;
  }
  // Every cell of `inner` is one of these.
  bool contains(const CellWindow& inner) const {
    return inner.col_begin >= col_begin && inner.col_end <= col_end && inner.row_begin >= row_begin &&
           inner.row_end <= row_end;
  }
  std::size_t cell_count() const {
    return empty() ? 0u
                   : static_cast<std::size_t>(col_end - col_begin) *
                         static_cast<std::size_t>(row_end - row_begin);
  }
};

struct GridSpec {
  double origin_x_m = 0.0;  // world x of the left edge of column 0
  double origin_y_m = 0.0;  // world y of the bottom edge of row 0
  double cell_m = 1.0;
  std::int32_t cols = 0;
  std::int32_t rows = 0;

  std::size_t cell_count() const {
    return static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows);
  }
  // The same cells at the same places, bit for bit.
  bool same_grid(const GridSpec& o) const {
    return origin_x_m == o.origin_x_m && origin_y_m == o.origin_y_m && cell_m == o.cell_m && cols == o.cols &&
           rows == o.rows;
  }
  double cell_area_m2() const { return cell_m * cell_m; }
  double width_m() const { return cell_m * cols; }
  double height_m() const { return cell_m * rows; }
  Box bounds() const {
    return Box{origin_x_m, origin_y_m, origin_x_m + width_m(), origin_y_m + height_m()};
  }

  std::size_t index(std::int32_t col, std::int32_t row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(cols) +
           static_cast<std::size_t>(col);
  }
  Vec2 cell_centre(std::int32_t col, std::int32_t row) const {
    return Vec2(origin_x_m + (col + 0.5) * cell_m, origin_y_m + (row + 0.5) * cell_m);
  }
  bool contains(const Vec2& q) const {
    return q.x() >= origin_x_m && q.y() >= origin_y_m && q.x() < origin_x_m + width_m() &&
           q.y() < origin_y_m + height_m();
  }

  // The cells whose centres fall inside the box, clipped to the grid.
  CellWindow window_of(const Box& box) const;
  CellWindow whole() const { return CellWindow{0, cols, 0, rows}; }

  // Checks the spec is usable and fits a storage of max_cells cells.
  Status validate(std::size_t max_cells) const;
};

}  // namespace dfcov
