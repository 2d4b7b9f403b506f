#include "report/report_thinning.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace dfcov::sim {

std::vector<std::size_t> thinned_rows(std::size_t n, std::size_t max_points) {
  std::vector<std::size_t> rows;
  if (n == 0) return rows;
  if (max_points < 2) max_points = 2;
  const std::size_t stride = n <= max_points ? 1 : (n - 1 + max_points - 2) / (max_points - 1);
  for (std::size_t k = 0; k < n; k += stride) rows.push_back(k);
  if (rows.back() != n - 1) rows.push_back(n - 1);
  return rows;
}

std::vector<double> stretch_minima(const std::vector<double>& values, const std::vector<std::size_t>& rows) {
  std::vector<double> out;
  out.reserve(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::size_t end = k + 1 < rows.size() ? rows[k + 1] : rows[k] + 1;
    double lowest = std::numeric_limits<double>::infinity();
    bool finite = false;
    for (std::size_t r = rows[k]; r < end && r < values.size(); ++r) {
      if (!std::isfinite(values[r])) continue;
      lowest = finite ? std::fmin(lowest, values[r]) : values[r];
      finite = true;
    }
    out.push_back(finite ? lowest : (rows[k] < values.size() ? values[rows[k]] : lowest));
  }
  return out;
}

double significant(double v, int digits) {
  if (!std::isfinite(v)) return v;
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return std::strtod(text, nullptr);
}

}  // namespace dfcov::sim
