#pragma once
// Runs a sweep's combinations as child `dfsim run` processes, at most `jobs` at once, so runs
// share nothing (a crash or a hang in one cannot touch another) and process mode works too.
#include <functional>
#include <string>
#include <vector>

#include "sweep/sweep_plan.hpp"

namespace dfcov::sim {

struct SweepRunOptions {
  std::string dfsim_executable;        // the program to run each combination with
  std::vector<std::string> run_flags;  // passed to every `dfsim run` (e.g. --mode processes)
  int jobs = 1;
};

// One per run, in plan order: the child's exit status (0 ok, 1 run failed, 2 bad input,
// 128 + n killed by signal n, -1 not started).
using SweepProgress = std::function<void(std::size_t run, int status, std::size_t finished)>;
std::vector<int> run_sweep(const SweepPlan& plan, const SweepRunOptions& options, const SweepProgress& progress);

}  // namespace dfcov::sim
