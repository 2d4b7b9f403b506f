// The density raster reader on arbitrary text and grid sizes. Beyond "no crash, no undefined
// behaviour": an accepted raster has exactly cols × rows values, each one the controller takes
// as a density (RasterValueCheck, the controller's own rule), and a refused one has an error.
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "fuzz_input.hpp"
#include "scenario/diagnostics.hpp"
#include "scenario/raster_csv.hpp"
#include "scenario/raster_value_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dfcov::fuzz::FuzzInput in(data, size);
  const std::int32_t cols = 1 + in.take<std::uint8_t>() % 16;
  const std::int32_t rows = 1 + in.take<std::uint8_t>() % 16;
  const std::string text = in.rest_as_text();
  dfcov::sim::scenario_read::Diagnostics diag("fuzz.toml");
  const auto values = dfcov::sim::scenario_read::parse_raster_csv(text, "fuzz.csv", cols, rows, {}, diag);
  if (values) {
    dfcov::fuzz::check(values->size() == static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows), "an accepted raster has cols x rows values");
    static dfcov::sim::scenario_read::RasterValueCheck check;
    for (const float v : *values) dfcov::fuzz::check(check.check(v) == dfcov::Status::ok, "every accepted value is a density the controller takes");
  } else {
    dfcov::fuzz::check(diag.count() > 0, "a refused raster has an error");
  }
  return 0;
}
