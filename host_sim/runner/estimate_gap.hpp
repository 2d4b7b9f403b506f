#pragma once
// How far one agent's estimate Î is from the truth I, over the whole map, at a metrics step.
#include <cstddef>

namespace dfcov::sim {

struct EstimateGap {
  // max over cells of |min(Î, C*) − min(I, C*)|: the error in the task map the agent works
  // from, d̂* = max(0, C* − Î), since coverage beyond C* changes nothing.
  double task_error = 0.0;
  // max over cells of Î − I, never below `excess_before`: an estimate above the truth credits
  // coverage nobody gave.
  double excess = 0.0;
};

EstimateGap estimate_gap(const double* estimated, const double* truth, std::size_t cells, double required,
                         double excess_before);

}  // namespace dfcov::sim
