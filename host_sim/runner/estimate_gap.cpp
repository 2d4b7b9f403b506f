#include "runner/estimate_gap.hpp"

#include <algorithm>
#include <cmath>

namespace dfcov::sim {

EstimateGap estimate_gap(const double* estimated, const double* truth, std::size_t cells, double required,
                         double excess_before) {
  double error = 0.0;
  double excess = excess_before;
  // The maxima may be taken in any order (this file is built with -fopenmp-simd), so they
  // vectorise: the same result for finite values, and this pass covers every agent's whole
  // map at each metrics step.
#pragma omp simd reduction(max : error, excess)
  for (std::size_t cell = 0; cell < cells; ++cell) {
    const double e = estimated[cell];
    const double t = truth[cell];
    excess = std::max(excess, e - t);
    error = std::max(error, std::fabs(std::min(e, required) - std::min(t, required)));
  }
  return {error, excess};
}

}  // namespace dfcov::sim
