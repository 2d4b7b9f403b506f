#include <algorithm>
#include <cstdio>
#include <map>
#include <utility>

#include "output/npy_file.hpp"
#include "output/plot.hpp"
#include "report/obstacle_overlay.hpp"
#include "report/run_outputs.hpp"
#include "report/time_tag.hpp"

namespace dfcov::sim {

namespace {

// Titles read naturally (file names: report/time_tag.hpp).
std::string time_title(double t_s) {
  char text[32];
  std::snprintf(text, sizeof text, "t = %.1f s", t_s);
  return text;
}

MapPicture map_of(const Scenario& scenario, const std::vector<double>& values, const std::string& title,
                  const std::string& colour_label) {
  MapPicture p;
  p.title = title;
  p.colour_label = colour_label;
  p.cols = scenario.grid.cols;
  p.rows = scenario.grid.rows;
  p.values = values;
  p.extent = scenario.grid.bounds();
  p.colour_min = 0.0;
  p.colour_max = values.empty() ? 1.0 : std::max(1e-9, *std::max_element(values.begin(), values.end()));
  return p;
}

void add_markers(MapPicture& picture, const Scenario& scenario, const std::vector<Pose>& poses) {
  for (std::size_t i = 0; i < poses.size() && i < scenario.agents.size(); ++i) {
    picture.markers.push_back({poses[i], std::to_string(scenario.agents[i].config.id)});
  }
}

}  // namespace

std::vector<std::string> write_run_pictures(const Scenario& scenario, const RunLog& log,
                                            const std::string& out_dir, std::string& error) {
  std::vector<std::string> files;
  auto keep = [&](const std::string& path, const std::string& failure) {
    if (!failure.empty() && error.empty()) error = failure;
    if (failure.empty()) files.push_back(path);
  };

  LinePlot xi;
  xi.title = scenario.name + ": normalised cost";
  xi.x_label = "t [s]";
  xi.y_label = "xi / xi(0)";
  xi.y_from_zero = true;
  PlotSeries xi_series{"xi/xi0", {}, {}};
  for (const MetricsRow& row : log.metrics) {
    xi_series.x.push_back(row.t_s);
    xi_series.y.push_back(row.xi_norm);
  }
  xi.series.push_back(std::move(xi_series));
  keep(out_dir + "/xi.png", write_line_plot_png(out_dir + "/xi.png", xi));

  // Pairwise distances and trajectories, from the agents' rows (grouped by time).
  std::map<std::uint16_t, std::vector<const AgentRow*>> by_agent;
  for (const AgentRow& row : log.agents) by_agent[row.id].push_back(&row);
  LinePlot pairs;
  pairs.title = scenario.name + ": inter-agent distances";
  pairs.x_label = "t [s]";
  pairs.y_label = "distance [m]";
  pairs.y_from_zero = true;
  if (!scenario.agents.empty()) {
    const auto& radii = scenario.agents.front().config.radii;
    pairs.reference_lines.push_back({radii.safety_m, "r"});
    pairs.reference_lines.push_back({radii.detection_m, "R"});
  }
  for (auto a = by_agent.begin(); a != by_agent.end(); ++a) {
    for (auto b = std::next(a); b != by_agent.end(); ++b) {
      PlotSeries s{std::to_string(a->first) + "-" + std::to_string(b->first), {}, {}};
      const std::size_t n = std::min(a->second.size(), b->second.size());
      for (std::size_t k = 0; k < n; ++k) {
        s.x.push_back(a->second[k]->t_s);
        s.y.push_back((a->second[k]->pose.position() - b->second[k]->pose.position()).norm());
      }
      pairs.series.push_back(std::move(s));
    }
  }
  keep(out_dir + "/pair_distances.png", write_line_plot_png(out_dir + "/pair_distances.png", pairs));

  // E_i(t) beside ξ(t) (docs/framework.md §15): who spends what, under which law.
  if (log.energy_known) {
    LinePlot energy;
    energy.title = scenario.name + ": energy E_i = integral of u'Ru";
    energy.x_label = "t [s]";
    energy.y_label = "E_i";
    energy.y_from_zero = true;
    for (const auto& [id, rows] : by_agent) {
      PlotSeries s{"agent " + std::to_string(id), {}, {}};
      for (const AgentRow* row : rows) {
        s.x.push_back(row->t_s);
        s.y.push_back(row->energy);
      }
      energy.series.push_back(std::move(s));
    }
    keep(out_dir + "/energy.png", write_line_plot_png(out_dir + "/energy.png", energy));
  }

  if (ctrl::is_time_varying(scenario.mission.task.kind) && log.inside_view) {
    LinePlot errors;
    errors.title = scenario.name + ": coverage estimation error";
    errors.x_label = "t [s]";
    errors.y_label = "max |min(I_hat,C*) - min(I,C*)| / C*";
    errors.y_from_zero = true;
    for (const auto& [id, rows] : by_agent) {
      PlotSeries s{"agent " + std::to_string(id), {}, {}};
      for (const AgentRow* row : rows) {
        s.x.push_back(row->t_s);
        s.y.push_back(row->estimate_error);
      }
      errors.series.push_back(std::move(s));
    }
    keep(out_dir + "/estimate_error.png", write_line_plot_png(out_dir + "/estimate_error.png", errors));
  }

  if (!log.maps.empty()) {
    MapPicture traj = map_of(scenario, log.maps.front().desired, scenario.name + ": trajectories over d*",
                             "d*");
    for (const auto& [id, rows] : by_agent) {
      MapPath path{std::to_string(id), {}};
      for (const AgentRow* row : rows) path.points.push_back(row->pose.position());
      traj.paths.push_back(std::move(path));
      if (!rows.empty()) traj.markers.push_back({rows.back()->pose, std::to_string(id)});
    }
    // Moving obstacles where they are at the end, beside the agents' final markers.
    add_obstacle_areas(scenario, log.agents.empty() ? 0.0 : log.agents.back().t_s, traj);
    keep(out_dir + "/trajectories.png", write_map_png(out_dir + "/trajectories.png", traj));
  }

  if (!log.believed_occupied.empty()) {
    // What the agents believe, against what is there: the cells each has seen occupied (and
    // heard of in tiles), drawn under the true obstacles at the end of the run.
    MapPicture beliefs = map_of(scenario, log.believed_occupied,
                                scenario.name + ": cells believed occupied (sigma = 0), at the end", "agents");
    beliefs.colour_max = std::max(1.0, static_cast<double>(scenario.agents.size()));
    add_obstacle_areas(scenario, log.agents.empty() ? 0.0 : log.agents.back().t_s, beliefs);
    keep(out_dir + "/believed_occupied.png", write_map_png(out_dir + "/believed_occupied.png", beliefs));
    const std::string npy = out_dir + "/believed_occupied.npy";
    keep(npy, write_npy_grid(npy, log.believed_occupied, scenario.grid.rows, scenario.grid.cols));
  }

  for (const MapSnapshot& snap : log.maps) {
    const std::string tag = time_tag(snap.t_s);
    MapPicture task = map_of(scenario, snap.desired, scenario.name + ": task map d* at " + time_title(snap.t_s), "d*");
    add_obstacle_areas(scenario, snap.t_s, task);
    add_markers(task, scenario, snap.poses);
    const std::string task_path = out_dir + "/task_map_" + tag + ".png";
    keep(task_path, write_map_png(task_path, task));
    MapPicture ctdf = map_of(scenario, snap.coverage, scenario.name + ": cTDF d at " + time_title(snap.t_s), "d");
    add_obstacle_areas(scenario, snap.t_s, ctdf);
    add_markers(ctdf, scenario, snap.poses);
    const std::string ctdf_path = out_dir + "/ctdf_" + tag + ".png";
    keep(ctdf_path, write_map_png(ctdf_path, ctdf));
    // The numbers behind both pictures, to redraw them without running again.
    for (const auto& [name, values] : {std::pair{"task_map_", &snap.desired}, std::pair{"ctdf_", &snap.coverage}}) {
      const std::string npy = out_dir + "/" + name + tag + ".npy";
      keep(npy, write_npy_grid(npy, *values, scenario.grid.rows, scenario.grid.cols));
    }
    // What each agent believed at the same instant (in-process coverage tasks only).
    for (std::size_t i = 0; i < snap.estimates.size() && i < scenario.agents.size(); ++i) {
      const std::string npy = out_dir + "/estimate_" + std::to_string(scenario.agents[i].config.id) + "_" + tag + ".npy";
      keep(npy, write_npy_grid(npy, snap.estimates[i], scenario.grid.rows, scenario.grid.cols));
    }
  }
  return files;
}

}  // namespace dfcov::sim
