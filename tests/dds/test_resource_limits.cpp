// The reader limits of resource_limits.hpp against what the controller's capacity lets a
// mission use (no DDS): a DensityTile is keyed by its place on the map, and a launcher that
// retasks with maps of other shapes keeps the tiles of every shape it sent alive, so the limit
// must hold every place that any map within kMaxMapCells can put a tile at.
#include <cstdint>

#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/estimate/coverage_tile.hpp"
#include "dfcov/dds/resource_limits.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

// Places (tile_col, tile_row) used by some cols × rows map with cols · rows ≤ cells: for each
// tile column, the most tile rows any such map has there.
std::int64_t tile_places(std::int64_t cells) {
  const std::int64_t side = dfcov::ctrl::kTileSideCells;
  std::int64_t places = 0;
  for (std::int64_t tile_col = 0; tile_col * side < cells; ++tile_col) {
    const std::int64_t cols = tile_col * side + 1;  // the narrowest map reaching this column
    const std::int64_t rows = cells / cols;
    places += (rows + side - 1) / side;
  }
  return places;
}

// The counting against a brute force over every shape, for a capacity small enough to mark.
void the_place_count_agrees_with_every_shape_marked(void** /*state*/) {
  constexpr std::int64_t kCells = 4096;
  constexpr std::int64_t kSide = dfcov::ctrl::kTileSideCells;
  constexpr std::int64_t kMaxTiles = (kCells + kSide - 1) / kSide;
  static bool used[kMaxTiles][kMaxTiles];
  std::int64_t marked = 0;
  for (std::int64_t cols = 1; cols <= kCells; ++cols) {
    const std::int64_t rows = kCells / cols;
    for (std::int64_t c = 0; c < (cols + kSide - 1) / kSide; ++c) {
      for (std::int64_t r = 0; r < (rows + kSide - 1) / kSide; ++r) {
        if (!used[c][r]) ++marked;
        used[c][r] = true;
      }
    }
  }
  assert_int_equal(tile_places(kCells), marked);
  // A 256 × 1 and a 1 × 256 map: 16 places each, one shared.
  assert_int_equal(tile_places(256), 31);
}

void every_place_a_map_can_use_fits_the_density_tile_limit(void** /*state*/) {
  const std::int64_t needed = tile_places(static_cast<std::int64_t>(dfcov::ctrl::kMaxMapCells));
  assert_true(needed <= dfcov::dds::kMaxDensityTileInstances);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(the_place_count_agrees_with_every_shape_marked),
      cmocka_unit_test(every_place_a_map_can_use_fits_the_density_tile_limit),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
