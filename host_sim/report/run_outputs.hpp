#pragma once
// Writes a run's outputs into its folder: metrics.csv, agents.csv, summary.json, the PNG
// pictures, the grids as .npy and report.html (SYSTEM.md, "Scenario files and outputs"). The
// same for every run mode.
#include <string>
#include <vector>

#include "runner/run_log.hpp"
#include "scenario/scenario.hpp"

namespace dfcov::sim {

struct WrittenOutputs {
  std::vector<std::string> files;  // every path written
  std::string error;               // empty on success; names the file that failed
};

WrittenOutputs write_run_outputs(const Scenario& scenario, const RunLog& log,
                                 const std::string& out_dir);

// The parts, for tests and other modes.
std::string write_metrics_csv(const RunLog& log, const std::string& path);
std::string write_agents_csv(const RunLog& log, const std::string& path);
// connectivity.csv: the true graph and each agent's λ̂2 per logged step (log.connectivity).
std::string write_connectivity_csv(const RunLog& log, const std::string& path);
std::string write_summary_json(const Scenario& scenario, const RunLog& log, const std::string& path);
// lambda2.png and distances.png, when the log has a graph; `error` as write_run_pictures.
std::vector<std::string> write_connectivity_pictures(const Scenario& scenario, const RunLog& log,
                                                     const std::string& out_dir, std::string& error);
// report.html (report/html_report.hpp), from the log and out_dir/summary.json, which must be
// written first; process mode calls it again once summary.json holds the robots' health.
std::string write_html_report(const Scenario& scenario, const RunLog& log, const std::string& out_dir);
std::vector<std::string> write_run_pictures(const Scenario& scenario, const RunLog& log,
                                            const std::string& out_dir, std::string& error);

}  // namespace dfcov::sim
