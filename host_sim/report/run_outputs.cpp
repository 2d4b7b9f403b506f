#include "report/run_outputs.hpp"

#include "report/html_report.hpp"

#include "scenario/file_text.hpp"

#include <filesystem>
#include <system_error>

namespace dfcov::sim {

WrittenOutputs write_run_outputs(const Scenario& scenario, const RunLog& log,
                                 const std::string& out_dir) {
  WrittenOutputs out;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    out.error = "cannot create output folder " + out_dir + ": " + ec.message();
    return out;
  }
  const std::string metrics = out_dir + "/metrics.csv";
  const std::string agents = out_dir + "/agents.csv";
  const std::string summary = out_dir + "/summary.json";
  const std::string scenario_copy = out_dir + "/scenario.toml";
  for (const auto& [path, failure] :
       {std::pair{metrics, write_metrics_csv(log, metrics)}, std::pair{agents, write_agents_csv(log, agents)},
        std::pair{summary, write_summary_json(scenario, log, summary)},
        std::pair{scenario_copy, scenario_read::write_file_text(scenario_copy, scenario.source_text)}}) {
    if (!failure.empty()) {
      out.error = failure;
      return out;
    }
    out.files.push_back(path);
  }
  // A run without a graph (one agent, unlimited radio, no [connectivity]) has no connectivity outputs.
  if (!log.connectivity.empty()) {
    const std::string connectivity = out_dir + "/connectivity.csv";
    const std::string failure = write_connectivity_csv(log, connectivity);
    if (!failure.empty()) {
      out.error = failure;
      return out;
    }
    out.files.push_back(connectivity);
  }
  std::vector<std::string> pictures = write_run_pictures(scenario, log, out_dir, out.error);
  out.files.insert(out.files.end(), pictures.begin(), pictures.end());
  std::vector<std::string> connectivity_pictures = write_connectivity_pictures(scenario, log, out_dir, out.error);
  out.files.insert(out.files.end(), connectivity_pictures.begin(), connectivity_pictures.end());
  // Last: the page embeds summary.json as written (process mode writes it again with the
  // robots' health, then the page too: app/dfsim_main.cpp).
  const std::string report = out_dir + "/report.html";
  if (const std::string failure = write_html_report(scenario, log, out_dir); !failure.empty()) {
    if (out.error.empty()) out.error = failure;
  } else {
    out.files.push_back(report);
  }
  return out;
}

}  // namespace dfcov::sim
