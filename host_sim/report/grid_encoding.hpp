#pragma once
// A grid for the report's pictures: one byte per cell, base64. The pictures need no more than
// the 256 levels of their colour map, and the exact numbers are in the run's .npy files; a
// 200 × 200 map then takes 53 kB instead of ~700 kB of JSON numbers.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace dfcov::sim {

// {"min": lo, "max": hi, "bytes": base64}: byte q of a cell is round(254 · (v − lo)/(hi − lo)),
// so v ≈ lo + q/254 · (hi − lo); 255 marks a cell with no finite value. Row-major as the grid
// (row 0 the lowest y).
nlohmann::json encode_grid(const std::vector<double>& values);

std::string base64(const std::vector<unsigned char>& bytes);

}  // namespace dfcov::sim
