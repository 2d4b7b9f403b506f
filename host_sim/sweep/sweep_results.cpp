#include "sweep/sweep_results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <cstdio>
#include <optional>
#include <utility>
#include <nlohmann/json.hpp>

#include "output/plot.hpp"
#include "report/csv_text.hpp"

namespace dfcov::sim {

namespace {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

// Tables keyed by agent id differ from run to run and are not figures of the sweep.
bool is_per_agent(const std::string& key) { return key == "controller_errors" || key == "final_modes" || key == "agents_detail"; }

void flatten(const nlohmann::json& j, const std::string& prefix, std::map<std::string, double>& out) {
  // The summary is at most three levels deep; an explicit stack keeps it so for any input.
  std::vector<std::pair<const nlohmann::json*, std::string>> stack = {{&j, prefix}};
  while (!stack.empty()) {
    const auto [node, name] = stack.back();
    stack.pop_back();
    if (node->is_object()) {
      for (auto it = node->begin(); it != node->end(); ++it) {
        if (name.empty() && is_per_agent(it.key())) continue;
        stack.push_back({&it.value(), name.empty() ? it.key() : name + '.' + it.key()});
      }
    } else if (node->is_number()) {
      out[name] = node->get<double>();
    } else if (node->is_boolean()) {
      out[name] = node->get<bool>() ? 1.0 : 0.0;
    }
  }
}

std::optional<double> as_number(const std::string& toml_text) {
  char* end = nullptr;
  const double v = std::strtod(toml_text.c_str(), &end);
  if (end == toml_text.c_str() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

SweepTable collect_sweep_figures(const SweepPlan& plan, std::string& error) {
  std::vector<std::map<std::string, double>> per_run(plan.runs.size());
  std::vector<std::string> names;
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    const std::string path = plan.runs[k].folder + "/summary.json";
    std::ifstream in(path);
    if (!in) continue;  // the run failed before writing it; its status says so
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded()) {
      if (error.empty()) error = "cannot parse " + path;
      continue;
    }
    flatten(j, "", per_run[k]);
    for (const auto& [name, value] : per_run[k]) {
      (void)value;
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  }
  std::sort(names.begin(), names.end());
  SweepTable table;
  table.figure_names = names;
  for (const auto& run : per_run) {
    std::vector<double> row;
    for (const std::string& name : names) {
      const auto it = run.find(name);
      row.push_back(it == run.end() ? kMissing : it->second);
    }
    table.figures.push_back(std::move(row));
  }
  return table;
}

std::string write_sweep_csv(const SweepPlan& plan, const std::vector<int>& status, const SweepTable& table,
                            const std::string& path) {
  std::ofstream out(path);
  if (!out) return "cannot write " + path;
  out << "run";
  for (const SweepAxis& axis : plan.axes) out << ',' << csv_field(axis.key);
  out << ",status";
  for (const std::string& name : table.figure_names) out << ',' << csv_field(name);
  out << '\n';
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    const std::string folder = plan.runs[k].folder;
    out << csv_field(folder.substr(folder.find_last_of('/') + 1));
    for (const ScenarioOverride& o : plan.runs[k].overrides) out << ',' << csv_field(o.value);
    out << ',' << (k < status.size() ? status[k] : -1);
    for (const double v : table.figures[k]) out << ',' << csv_cell(v);
    out << '\n';
  }
  return out ? std::string() : "error while writing " + path;
}

std::string write_sweep_picture(const SweepPlan& plan, const SweepTable& table, const std::string& figure,
                                const std::string& path) {
  const auto column = std::find(table.figure_names.begin(), table.figure_names.end(), figure);
  if (column == table.figure_names.end()) return "no run reported '" + figure + "' in its summary.json";
  const std::size_t c = static_cast<std::size_t>(column - table.figure_names.begin());
  if (plan.axes.empty()) return "a sweep needs at least one --set";
  const SweepAxis& first = plan.axes.front();
  bool numeric = true;
  for (const std::string& v : first.values) numeric = numeric && as_number(v).has_value();

  LinePlot plot;
  plot.title = figure + " over " + first.key;
  plot.x_label = numeric ? first.key : first.key + " (index of the value)";
  plot.y_label = figure;
  // The first axis varies slowest, so run k has first-axis index k / stride.
  const std::size_t stride = plan.runs.size() / first.values.size();
  for (std::size_t rest = 0; rest < stride; ++rest) {
    PlotSeries series;
    // Named by the axes that vary, each by its last key part: legends have little room.
    for (std::size_t i = 1; i < plan.axes.size(); ++i) {
      if (plan.axes[i].values.size() < 2) continue;
      if (!series.label.empty()) series.label += ", ";
      const ScenarioOverride& o = plan.runs[rest].overrides[i];
      series.label += o.key.substr(o.key.find_last_of('.') + 1) + '=' + o.value;
    }
    for (std::size_t a = 0; a < first.values.size(); ++a) {
      const double y = table.figures[a * stride + rest][c];
      if (std::isnan(y)) continue;
      series.x.push_back(numeric ? *as_number(first.values[a]) : static_cast<double>(a));
      series.y.push_back(y);
    }
    // Values may be listed in any order; the line joins them by x.
    std::vector<std::pair<double, double>> points;
    for (std::size_t i = 0; i < series.x.size(); ++i) points.push_back({series.x[i], series.y[i]});
    std::sort(points.begin(), points.end());
    for (std::size_t i = 0; i < points.size(); ++i) {
      series.x[i] = points[i].first;
      series.y[i] = points[i].second;
    }
    plot.series.push_back(std::move(series));
  }
  return write_line_plot_png(path, plot);
}

}  // namespace dfcov::sim
