#include "scenario/world_section.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include "dfcov/controller/capacity.hpp"
#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

namespace {

// The number of cells along one side, when `length_m` is a whole number of cells.
std::optional<std::int32_t> cells_along(double length_m, double cell_m, const char* side,
                                        const Field<std::vector<double>>& size, Diagnostics& diag) {
  const std::string what = size.origin.path + ": " + side + ' ' + format_number(length_m) + " m";
  if (!(length_m > 0.0)) {
    diag.error(size.origin.place, what + " must be > 0");
    return std::nullopt;
  }
  const double cells = length_m / cell_m;
  if (cells > static_cast<double>(std::numeric_limits<std::int32_t>::max())) {
    diag.error(size.origin.place, what + " is " + format_number(cells) + " cells of " +
                                      format_number(cell_m) + " m: far more than the map can hold");
    return std::nullopt;
  }
  const double whole = std::round(cells);
  // Relative tolerance: 40 / 0.1 is 399.99999999999994 in binary floating point.
  if (whole < 1.0 || std::fabs(whole * cell_m - length_m) > 1e-9 * length_m) {
    diag.error(size.origin.place, what + " is not a whole number of cells of " +
                                      format_number(cell_m) + " m (" + format_number(cells) +
                                      " cells)");
    return std::nullopt;
  }
  return static_cast<std::int32_t>(whole);
}

}  // namespace

std::optional<GridSpec> read_world(const TableView& world, Diagnostics& diag) {
  check_keys(world, {"origin_m", "size_m", "cell_m"}, diag);
  const auto origin = get_numbers(world, "origin_m", 2, Need::required, diag);
  const auto size = get_numbers(world, "size_m", 2, Need::required, diag);
  const auto cell = get_number(world, "cell_m", Need::required, diag);
  if (!origin.value || !size.value || !cell.value) return std::nullopt;

  GridSpec grid;
  grid.origin_x_m = (*origin.value)[0];
  grid.origin_y_m = (*origin.value)[1];
  grid.cell_m = *cell.value;
  grid.cols = 1;
  grid.rows = 1;
  // The grid's own check decides whether the cell size is usable; a 1 × 1 grid isolates it.
  if (!is_ok(grid.validate(ctrl::kMaxMapCells))) {
    diag.error(cell.origin.place,
               cell.origin.path + ": must be > 0, got " + format_number(*cell.value));
    return std::nullopt;
  }
  const auto cols = cells_along((*size.value)[0], grid.cell_m, "width", size, diag);
  const auto rows = cells_along((*size.value)[1], grid.cell_m, "height", size, diag);
  if (!cols || !rows) return std::nullopt;
  grid.cols = *cols;
  grid.rows = *rows;
  const Status status = grid.validate(ctrl::kMaxMapCells);
  if (status == Status::capacity_exceeded) {
    diag.error(world.place(),
               "world: " + std::to_string(grid.cols) + " × " + std::to_string(grid.rows) + " = " +
                   std::to_string(grid.cell_count()) + " cells exceed the controller's map capacity of " +
                   std::to_string(ctrl::kMaxMapCells) +
                   " cells (ctrl::kMaxMapCells); use a larger cell_m or a smaller size_m");
    return std::nullopt;
  }
  if (!is_ok(status)) {
    diag.error(world.place(), std::string("world: the grid is rejected (") + status_name(status) + ')');
    return std::nullopt;
  }
  return grid;
}

}  // namespace dfcov::sim::scenario_read
