// The connectivity pictures (thesis Figs 2.12, 2.13): the true λ2 against every agent's λ̂2,
// and the smallest and largest inter-agent distance against r and R_com.
#include <algorithm>
#include <cmath>

#include "output/plot.hpp"
#include "report/run_outputs.hpp"
#include "world/true_connectivity.hpp"

namespace dfcov::sim {

namespace {

LinePlot lambda2_plot(const Scenario& scenario, const RunLog& log) {
  LinePlot plot;
  plot.title = scenario.name + ": algebraic connectivity";
  plot.x_label = "t [s]";
  plot.y_label = "lambda2";
  plot.y_from_zero = true;
  if (scenario.connectivity && scenario.connectivity->enabled) {
    plot.reference_lines.push_back({scenario.connectivity->barrier_epsilon, "epsilon"});
  }
  PlotSeries truth{"true lambda2", {}, {}};
  for (const ConnectivityRow& row : log.connectivity) {
    truth.x.push_back(row.t_s);
    truth.y.push_back(row.truth.lambda2);
  }
  plot.series.push_back(std::move(truth));
  for (std::size_t i = 0; i < log.agent_ids.size(); ++i) {
    PlotSeries estimate{"agent " + std::to_string(log.agent_ids[i]), {}, {}};
    bool any = false;
    for (const ConnectivityRow& row : log.connectivity) {
      const double value = i < row.lambda2_estimates.size() ? row.lambda2_estimates[i] : std::nan("");
      any = any || !std::isnan(value);
      estimate.x.push_back(row.t_s);
      estimate.y.push_back(value);
    }
    // Agents without an estimator (control off, process mode) would only crowd the legend.
    if (any) plot.series.push_back(std::move(estimate));
  }
  return plot;
}

LinePlot distances_plot(const Scenario& scenario, const RunLog& log, const ctrl::ConnectivityParams& params) {
  LinePlot plot;
  plot.title = scenario.name + ": smallest and largest inter-agent distance";
  plot.x_label = "t [s]";
  plot.y_label = "distance [m]";
  plot.y_from_zero = true;
  plot.reference_lines.push_back({scenario.agents.front().config.radii.safety_m, "r"});
  plot.reference_lines.push_back({params.range_m, "R_com"});
  PlotSeries smallest{"min distance", {}, {}};
  PlotSeries largest{"max distance", {}, {}};
  for (const ConnectivityRow& row : log.connectivity) {
    smallest.x.push_back(row.t_s);
    smallest.y.push_back(row.truth.min_distance_m);
    largest.x.push_back(row.t_s);
    largest.y.push_back(row.truth.max_distance_m);
  }
  plot.series.push_back(std::move(smallest));
  plot.series.push_back(std::move(largest));
  return plot;
}

}  // namespace

std::vector<std::string> write_connectivity_pictures(const Scenario& scenario, const RunLog& log,
                                                     const std::string& out_dir, std::string& error) {
  std::vector<std::string> files;
  const std::optional<ctrl::ConnectivityParams> params = truth_connectivity_params(scenario);
  if (log.connectivity.empty() || !params) return files;
  auto keep = [&](const std::string& path, const std::string& failure) {
    if (!failure.empty() && error.empty()) error = failure;
    if (failure.empty()) files.push_back(path);
  };
  const std::string lambda2 = out_dir + "/lambda2.png";
  keep(lambda2, write_line_plot_png(lambda2, lambda2_plot(scenario, log)));
  const std::string distances = out_dir + "/distances.png";
  keep(distances, write_line_plot_png(distances, distances_plot(scenario, log, *params)));
  return files;
}

}  // namespace dfcov::sim
