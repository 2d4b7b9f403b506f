#pragma once
// A parameter sweep (dfsim sweep): every combination of the `--set KEY=V1,V2,...` axes over
// one scenario, each checked by the loader before any runs, each in a folder of its own.
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace dfcov::sim {

struct SweepRun {
  std::string folder;                       // out_dir/run_000, ...
  std::vector<ScenarioOverride> overrides;  // one value per axis, in axis order
};

struct SweepPlan {
  std::string scenario_path;
  std::vector<SweepAxis> axes;
  std::vector<SweepRun> runs;
  std::vector<std::string> errors;  // every combination the loader refuses, with its errors
};

// Loads the scenario once per combination (so a misspelt key or a value out of range is
// reported before anything runs) and names the folders.
SweepPlan plan_sweep(const std::string& scenario_path, const std::vector<SweepAxis>& axes,
                     const std::string& out_dir);

}  // namespace dfcov::sim
