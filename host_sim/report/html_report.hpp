#pragma once
// report.html: one self-contained page per run (no network, no external files) that shows the
// scenario, the summary figures, the series over time, the trajectories, the maps at the logged
// times with a time slider, each agent's modes and, in process mode, the robots' health. The
// numbers are embedded as JSON and drawn by the page's own script (report/page/).
#include <nlohmann/json.hpp>
#include <string>

#include "runner/run_log.hpp"
#include "scenario/scenario.hpp"

namespace dfcov::sim {

// At most this many points per series in the page (the CSV files keep every logged row).
inline constexpr std::size_t kReportMaxPoints = 2000;

// The page's data: `summary` is summary.json as written (process mode adds its "processes").
nlohmann::json report_data(const Scenario& scenario, const RunLog& log, const nlohmann::json& summary);

// The whole page around `data`.
std::string report_html(const nlohmann::json& data);

// write_html_report (report/run_outputs.hpp) writes report_html(report_data(...)).

}  // namespace dfcov::sim
