#pragma once
// A density raster in CSV: one line per grid row, the first line the TOP row (max y) as in an
// image, so the file looks like the map. '#' comment lines and blank lines are ignored.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scenario/diagnostics.hpp"

namespace dfcov::sim::scenario_read {

// Reads `cols` × `rows` values into row-major order with row 0 at the BOTTOM (min y), the
// order of the map. Problems name `csv_path` and its line; they are listed at `anchor`, the
// place of the scenario key (`key_path`, e.g. "task.raster") that names the file. A file that
// cannot be read is reported at that key, since the fix is made there.
std::optional<std::vector<float>> read_raster_csv(const std::string& csv_path, std::int32_t cols,
                                                  std::int32_t rows, const std::string& key_path,
                                                  Place anchor, Diagnostics& diag);

// The same from text already read (`csv_path` names it in messages).
std::optional<std::vector<float>> parse_raster_csv(const std::string& text,
                                                   const std::string& csv_path, std::int32_t cols,
                                                   std::int32_t rows, Place anchor,
                                                   Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
