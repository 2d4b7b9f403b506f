// GridSpec::window_of: the cells whose centres lie in a box, clamped to the map.
//
//  * against its definition, cell by cell: a column c is in the window exactly when
//    (min − origin)/cell − ½ ≤ c ≤ (max − origin)/cell − ½, evaluated with std::ceil and
//    std::floor in the same expression as the code (the reference the library call-free version
//    replaced), for random boxes, boxes whose edges fall on cell centres and one ulp either side
//    of them, boxes far outside the map, and NaN or infinite edges;
//  * every centre of a window lies in the box and every centre of the map outside the window's
//    columns (rows) does not, for boxes whose edges are not within 1e-9 m of a centre.
#include <cmath>
#include <cstdint>
#include <limits>

#include "dfcov/common/geometry.hpp"
#include "dfcov/common/grid.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Box;
using dfcov::CellWindow;
using dfcov::GridSpec;
using dfcov::test::Rng;

std::int32_t reference_index(double value, std::int32_t hi) {
  if (!(value > 0)) return 0;  // also NaN
  if (value > hi) return hi;
  return static_cast<std::int32_t>(value);
}

CellWindow reference_window(const GridSpec& g, const Box& box) {
  CellWindow w;
  w.col_begin = reference_index(std::ceil((box.min_x_m - g.origin_x_m) / g.cell_m - 0.5), g.cols);
  w.col_end = reference_index(std::floor((box.max_x_m - g.origin_x_m) / g.cell_m - 0.5) + 1.0, g.cols);
  w.row_begin = reference_index(std::ceil((box.min_y_m - g.origin_y_m) / g.cell_m - 0.5), g.rows);
  w.row_end = reference_index(std::floor((box.max_y_m - g.origin_y_m) / g.cell_m - 0.5) + 1.0, g.rows);
  return w;
}

void expect_reference(const GridSpec& g, const Box& box) {
  const CellWindow got = g.window_of(box);
  const CellWindow want = reference_window(g, box);
  if (!got.same_cells(want)) {
    print_error("box [%.17g, %.17g] × [%.17g, %.17g]: window cols [%d, %d) rows [%d, %d), expected [%d, %d) [%d, %d)\n",
                box.min_x_m, box.max_x_m, box.min_y_m, box.max_y_m, got.col_begin, got.col_end, got.row_begin,
                got.row_end, want.col_begin, want.col_end, want.row_begin, want.row_end);
    fail();
  }
}

GridSpec test_grid() {
  GridSpec g;
  g.origin_x_m = -12.3;
  g.origin_y_m = 4.5;
  g.cell_m = 0.4;
  g.cols = 250;
  g.rows = 90;
  return g;
}

void matches_the_floor_and_ceil_definition(void** /*state*/) {
  const GridSpec g = test_grid();
  Rng rng(0x6e1dull);
  const double width = g.cols * g.cell_m;
  const double height = g.rows * g.cell_m;
  for (int i = 0; i < 20000; ++i) {
    const double x0 = g.origin_x_m + rng.uniform(-0.3, 1.3) * width;
    const double y0 = g.origin_y_m + rng.uniform(-0.3, 1.3) * height;
    expect_reference(g, Box{x0, y0, x0 + rng.uniform(-1.0, 30.0), y0 + rng.uniform(-1.0, 30.0)});
  }
  // Edges on cell centres, and one and two ulps either side, at both ends of the map.
  for (std::int32_t c = -3; c <= g.cols + 3; ++c) {
    const double centre = g.origin_x_m + (c + 0.5) * g.cell_m;
    double below = centre;
    double above = centre;
    for (int u = 0; u < 3; ++u) {
      expect_reference(g, Box{below, g.origin_y_m, above, g.origin_y_m + 1.0});
      expect_reference(g, Box{above, below - 40.0, below + 3.0, above});
      below = std::nextafter(below, -std::numeric_limits<double>::infinity());
      above = std::nextafter(above, std::numeric_limits<double>::infinity());
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double big = 1e300;
  for (const Box& box : {Box{-inf, -inf, inf, inf}, Box{nan, nan, nan, nan}, Box{-big, -big, big, big},
                         Box{big, big, -big, -big}, Box{-1e12, 5.0, -1e11, 6.0}, Box{1e12, 5.0, 2e12, 6.0},
                         Box{nan, 5.0, 0.0, 6.0}, Box{0.0, 5.0, nan, 6.0}, Box{-inf, 5.0, -inf, 6.0}}) {
    expect_reference(g, box);
  }
}

void holds_exactly_the_centres_in_the_box(void** /*state*/) {
  const GridSpec g = test_grid();
  Rng rng(0xb0c5ull);
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const double x0 = g.origin_x_m + rng.uniform(-5.0, 105.0);
    const double x1 = x0 + rng.uniform(0.0, 20.0);
    const double y0 = g.origin_y_m + rng.uniform(-5.0, 40.0);
    const double y1 = y0 + rng.uniform(0.0, 20.0);
    const CellWindow w = g.window_of(Box{x0, y0, x1, y1});
    for (std::int32_t c = 0; c < g.cols; ++c) {
      const double x = g.cell_centre(c, 0).x();
      if (std::fabs(x - x0) < 1e-9 || std::fabs(x - x1) < 1e-9) continue;
      const bool inside = x >= x0 && x <= x1;
      assert_int_equal(inside, c >= w.col_begin && c < w.col_end);
      ++checked;
    }
    for (std::int32_t r = 0; r < g.rows; ++r) {
      const double y = g.cell_centre(0, r).y();
      if (std::fabs(y - y0) < 1e-9 || std::fabs(y - y1) < 1e-9) continue;
      const bool inside = y >= y0 && y <= y1;
      assert_int_equal(inside, r >= w.row_begin && r < w.row_end);
    }
  }
  assert_true(checked > 100000);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(matches_the_floor_and_ceil_definition),
      cmocka_unit_test(holds_exactly_the_centres_in_the_box),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
