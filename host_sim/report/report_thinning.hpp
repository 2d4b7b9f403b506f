#pragma once
// Keeping a report small: which logged rows a figure plots, and numbers spelt short. A 400 s
// run logs a few thousand rows; a figure needs no more points than a screen has pixels across.
#include <cstddef>
#include <vector>

namespace dfcov::sim {

// At most max_points indices into n rows, evenly strided, always the first and the last row
// (so a series starts and ends where the CSV does). All rows when n ≤ max_points.
std::vector<std::size_t> thinned_rows(std::size_t n, std::size_t max_points);

// The smallest value of each stretch between consecutive kept rows (the last kept row alone),
// for the distances: thinning must not hide the closest approach. Non-finite values (no
// obstacle, one agent) count only where the whole stretch has nothing else.
std::vector<double> stretch_minima(const std::vector<double>& values, const std::vector<std::size_t>& rows);

// v to `digits` significant digits, so that its JSON spelling is short ("0.123457", not
// "0.12345678901234568"). Non-finite values are returned as they are.
double significant(double v, int digits);

}  // namespace dfcov::sim
