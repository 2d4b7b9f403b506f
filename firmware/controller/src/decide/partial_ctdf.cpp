#include "dfcov/controller/decide/partial_ctdf.hpp"

namespace dfcov::ctrl {

WindowedAdf window_on(const GridSpec& grid, const PreparedAdf& adf) {
  return WindowedAdf{adf, grid.window_of(adf.window)};
}

void collect_overlapping(const GridSpec& grid, Span<const PlacedAdf> neighbours, const Box& region,
                         OverlappingAdfs& out) {
  out.clear();
  for (const PlacedAdf& other : neighbours) {
    const PreparedAdf prepared = prepare_adf(other.params, other.pose);
    if (prepared.window.overlaps(region)) (void)out.push_back(window_on(grid, prepared));
  }
}

std::int32_t covering_count(const OverlappingAdfs& overlapping, std::int32_t col, std::int32_t row) {
  std::int32_t count = 0;
  for (const WindowedAdf& other : overlapping) count += other.covers(col, row) ? 1 : 0;
  return count;
}

double others_coverage(const OverlappingAdfs& overlapping, std::int32_t col, std::int32_t row, const Vec2& q) {
  double sum = 0.0;
  for (const WindowedAdf& other : overlapping) sum += other.value_at(col, row, q);
  return sum;
}

}  // namespace dfcov::ctrl
