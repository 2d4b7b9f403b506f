#pragma once
// The sweep's table and picture, read back from each run's summary.json.
#include <string>
#include <vector>

#include "sweep/sweep_plan.hpp"

namespace dfcov::sim {

struct SweepTable {
  std::vector<std::string> figure_names;  // dotted summary.json paths: final.xi_norm, run.min_pair_distance, ...
  // One row per run, in plan order: the figures (NaN where a run has none, e.g. it failed).
  std::vector<std::vector<double>> figures;
};

// Every number (and boolean, as 0/1) in the runs' summary.json files, per-agent tables left
// out. `error` names the first run whose summary exists but cannot be read.
SweepTable collect_sweep_figures(const SweepPlan& plan, std::string& error);

// results.csv: run, one column per axis (the TOML value), status, then every figure.
std::string write_sweep_csv(const SweepPlan& plan, const std::vector<int>& status, const SweepTable& table,
                            const std::string& path);

// sweep.png: `figure` against the first axis, one line per combination of the other axes.
// The first axis' values are the x positions when all are numbers, else their indices.
std::string write_sweep_picture(const SweepPlan& plan, const SweepTable& table, const std::string& figure,
                                const std::string& path);

}  // namespace dfcov::sim
