// RasterAssembler (firmware/agent/raster_assembler.hpp): DensityTiles of 16 × 16 cells → one value
// per map cell, complete only when every tile of the mission is in; bad tiles change nothing.
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "dfcov/agent/raster_assembler.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::GridSpec;
using dfcov::Span;
using dfcov::Status;
using dfcov::agent::RasterAssembler;

// 20 × 18 cells: 2 × 2 tiles, the right and top ones partly outside the map.
GridSpec grid() {
  GridSpec g;
  g.cell_m = 0.5;
  g.cols = 20;
  g.rows = 18;
  return g;
}

std::array<float, 256> tile_values(std::int32_t tile_col, std::int32_t tile_row) {
  std::array<float, 256> v{};
  for (int r = 0; r < 16; ++r) {
    for (int c = 0; c < 16; ++c) {
      v[static_cast<std::size_t>(r * 16 + c)] = static_cast<float>((tile_row * 16 + r) * 100 + tile_col * 16 + c);
    }
  }
  return v;
}

Status add(RasterAssembler& a, std::uint32_t mission, std::int32_t col, std::int32_t row, const std::array<float, 256>& v) {
  return a.add(mission, col, row, Span<const float>(v.data(), v.size()));
}

void every_tile_lands_in_its_cells(void** /*state*/) {
  auto a = std::make_unique<RasterAssembler>();
  assert_int_equal(static_cast<int>(a->begin(7, grid(), 4)), 0);
  assert_false(a->complete());
  for (std::int32_t row = 0; row < 2; ++row) {
    for (std::int32_t col = 0; col < 2; ++col) {
      assert_false(a->complete());
      assert_int_equal(static_cast<int>(add(*a, 7, col, row, tile_values(col, row))), 0);
    }
  }
  assert_true(a->complete());
  const Span<const float> v = a->values();
  assert_int_equal(v.size(), 20 * 18);
  for (int row = 0; row < 18; ++row) {
    for (int col = 0; col < 20; ++col) {
      assert_close(v[grid().index(col, row)], static_cast<double>(row * 100 + col), 0.0, 0.0);
    }
  }
}

void repeats_do_not_complete_and_bad_tiles_are_refused(void** /*state*/) {
  auto a = std::make_unique<RasterAssembler>();
  assert_int_equal(static_cast<int>(a->begin(7, grid(), 4)), 0);
  for (int i = 0; i < 4; ++i) assert_int_equal(static_cast<int>(add(*a, 7, 0, 0, tile_values(0, 0))), 0);
  assert_false(a->complete());
  assert_int_equal(static_cast<int>(add(*a, 8, 1, 0, tile_values(1, 0))), static_cast<int>(Status::unknown_id));
  assert_int_equal(static_cast<int>(add(*a, 7, 2, 0, tile_values(1, 0))), static_cast<int>(Status::out_of_range));
  assert_int_equal(static_cast<int>(add(*a, 7, 0, -1, tile_values(1, 0))), static_cast<int>(Status::out_of_range));
  auto bad = tile_values(1, 0);
  bad[17] = std::numeric_limits<float>::quiet_NaN();
  assert_int_equal(static_cast<int>(add(*a, 7, 1, 0, bad)), static_cast<int>(Status::not_finite));
  bad[17] = -1.0f;
  assert_int_equal(static_cast<int>(add(*a, 7, 1, 0, bad)), static_cast<int>(Status::invalid_argument));
  assert_close(a->values()[grid().index(17, 1)], 0.0, 0.0, 0.0);  // the refused tile left nothing
  // Outside the map a tile may hold anything: those cells are not the map's.
  auto edge = tile_values(1, 1);
  edge[15 * 16 + 15] = std::numeric_limits<float>::quiet_NaN();  // cell (31, 31): beyond 20 × 18
  assert_int_equal(static_cast<int>(add(*a, 7, 1, 1, edge)), 0);
}

void the_tile_count_must_match_the_grid(void** /*state*/) {
  auto a = std::make_unique<RasterAssembler>();
  assert_int_equal(static_cast<int>(a->begin(7, grid(), 3)), static_cast<int>(Status::invalid_argument));
  assert_false(a->active());
  GridSpec g = grid();
  g.cols = 0;
  assert_int_not_equal(static_cast<int>(a->begin(7, g, 0)), 0);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(every_tile_lands_in_its_cells),
      cmocka_unit_test(repeats_do_not_complete_and_bad_tiles_are_refused),
      cmocka_unit_test(the_tile_count_must_match_the_grid),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
