// The data report.html draws from: every number comes from the run's log (the same rows the CSV
// files hold, thinned to kReportMaxPoints per series) or from summary.json as written.
#include <algorithm>
#include <cmath>
#include <map>

#include "output/plot.hpp"
#include "report/grid_encoding.hpp"
#include "report/html_report.hpp"
#include "report/obstacle_overlay.hpp"
#include "report/report_thinning.hpp"
#include "report/time_tag.hpp"

namespace dfcov::sim {

namespace {

using nlohmann::json;

// Six significant digits: finer than any figure shows, and well within the tolerance a reader
// comparing with the CSV files (nine digits) would use. NaN and ±inf become null.
json short_number(double v) { return std::isfinite(v) ? json(significant(v, 6)) : json(nullptr); }

template <typename Get>
json thinned_series(const std::vector<std::size_t>& rows, Get get) {
  json out = json::array();
  for (const std::size_t r : rows) out.push_back(short_number(get(r)));
  return out;
}

json numbers(const std::vector<double>& values) {
  json out = json::array();
  for (const double v : values) out.push_back(short_number(v));
  return out;
}

json scenario_json(const Scenario& scenario, const RunLog& log) {
  json s;
  s["name"] = scenario.name;
  s["description"] = scenario.description;
  s["file"] = scenario.source_path;
  s["text"] = scenario.source_text;
  s["mode"] = log.mode;
  s["duration_s"] = scenario.duration_s;
  s["period_s"] = scenario.period_s;
  s["world"] = {{"origin_x_m", scenario.grid.origin_x_m},
                {"origin_y_m", scenario.grid.origin_y_m},
                {"cell_m", scenario.grid.cell_m},
                {"cols", scenario.grid.cols},
                {"rows", scenario.grid.rows}};
  if (!scenario.agents.empty()) {
    s["safety_m"] = scenario.agents.front().config.radii.safety_m;
    s["detection_m"] = scenario.agents.front().config.radii.detection_m;
  }
  // C*: where an estimate reaches it, the task is met (the page's colours for Î stop there).
  s["required_coverage"] =
      ctrl::is_time_varying(scenario.mission.task.kind) ? json(scenario.mission.task.required_coverage) : json(nullptr);
  s["obstacle_safety_m"] = scenario.obstacles.empty() ? json(nullptr) : json(scenario.obstacle_radii.safety_m);
  return s;
}

json metrics_json(const RunLog& log) {
  const std::vector<std::size_t> rows = thinned_rows(log.metrics.size(), kReportMaxPoints);
  std::vector<double> pair;
  std::vector<double> obstacle;
  for (const MetricsRow& row : log.metrics) {
    pair.push_back(row.truth.min_pair_distance_m);
    obstacle.push_back(row.truth.min_obstacle_distance_m);
  }
  const std::vector<MetricsRow>& m = log.metrics;
  json j;
  j["rows"] = log.metrics.size();
  j["t"] = thinned_series(rows, [&](std::size_t r) { return m[r].t_s; });
  j["xi_norm"] = thinned_series(rows, [&](std::size_t r) { return m[r].xi_norm; });
  j["xi"] = thinned_series(rows, [&](std::size_t r) { return m[r].truth.xi; });
  j["covered_fraction"] = thinned_series(rows, [&](std::size_t r) { return m[r].truth.covered_fraction; });
  j["covered_fraction_reachable"] =
      thinned_series(rows, [&](std::size_t r) { return m[r].truth.covered_fraction_reachable; });
  // The distances are minima over each thinned stretch: the closest approach always shows.
  j["min_pair_distance"] = numbers(stretch_minima(pair, rows));
  j["min_obstacle_distance"] = numbers(stretch_minima(obstacle, rows));
  return j;
}

// Per agent, in scenario order: its logged rows (thinned), and its modes as runs over every
// row, so that a short spell in a mode is not lost to thinning.
// `estimates_known`: the estimate errors were measured (in-process coverage tasks).
json agents_json(const RunLog& log, bool estimates_known, json& mode_names) {
  std::map<std::uint16_t, std::vector<const AgentRow*>> by_agent;
  for (const AgentRow& row : log.agents) by_agent[row.id].push_back(&row);
  std::vector<std::string> names;
  const auto mode_index = [&](const std::string& mode) {
    const auto it = std::find(names.begin(), names.end(), mode);
    if (it != names.end()) return static_cast<int>(it - names.begin());
    names.push_back(mode);
    return static_cast<int>(names.size() - 1);
  };
  json out = json::array();
  for (const std::uint16_t id : log.agent_ids) {
    const std::vector<const AgentRow*>& all = by_agent[id];
    const std::vector<std::size_t> rows = thinned_rows(all.size(), kReportMaxPoints);
    json a;
    a["id"] = id;
    a["rows"] = all.size();
    a["t"] = thinned_series(rows, [&](std::size_t r) { return all[r]->t_s; });
    a["x"] = thinned_series(rows, [&](std::size_t r) { return all[r]->pose.x_m; });
    a["y"] = thinned_series(rows, [&](std::size_t r) { return all[r]->pose.y_m; });
    a["theta"] = thinned_series(rows, [&](std::size_t r) { return all[r]->pose.theta_rad; });
    a["energy"] = log.energy_known ? thinned_series(rows, [&](std::size_t r) { return all[r]->energy; }) : json(nullptr);
    a["estimate_error"] =
        estimates_known ? thinned_series(rows, [&](std::size_t r) { return all[r]->estimate_error; }) : json(nullptr);
    json modes = json::array();
    int last = -1;
    for (const AgentRow* row : all) {
      const int m = mode_index(row->mode);
      if (m != last) modes.push_back({short_number(row->t_s), m});
      last = m;
    }
    a["modes"] = modes;
    a["last_t"] = all.empty() ? json(nullptr) : short_number(all.back()->t_s);
    out.push_back(std::move(a));
  }
  mode_names = names;
  return out;
}

json connectivity_json(const RunLog& log) {
  if (log.connectivity.empty()) return nullptr;
  const std::vector<std::size_t> rows = thinned_rows(log.connectivity.size(), kReportMaxPoints);
  const auto& c = log.connectivity;
  return {{"rows", c.size()},
          {"t", thinned_series(rows, [&](std::size_t r) { return c[r].t_s; })},
          {"lambda2_true", thinned_series(rows, [&](std::size_t r) { return c[r].truth.lambda2; })}};
}

// The obstacles' outlines at t (moving ones where they are then).
json obstacles_at(const Scenario& scenario, double t_s) {
  MapPicture picture;
  add_obstacle_areas(scenario, t_s, picture);
  json out = json::array();
  for (const MapArea& area : picture.areas) {
    json points = json::array();
    for (const Vec2& p : area.outline) points.push_back({short_number(p.x()), short_number(p.y())});
    out.push_back({{"moving", area.moving}, {"outline", points}});
  }
  return out;
}

json maps_json(const Scenario& scenario, const RunLog& log) {
  json j;
  j["rows"] = scenario.grid.rows;
  j["cols"] = scenario.grid.cols;
  json times = json::array();
  json tags = json::array();
  json desired = json::array();
  json coverage = json::array();
  json poses = json::array();
  json obstacles = json::array();
  json estimates = json::object();
  for (const MapSnapshot& snap : log.maps) {
    times.push_back(snap.t_s);
    tags.push_back(time_tag(snap.t_s));
    desired.push_back(encode_grid(snap.desired));
    coverage.push_back(encode_grid(snap.coverage));
    json at = json::array();
    for (const Pose& p : snap.poses) at.push_back({short_number(p.x_m), short_number(p.y_m), short_number(p.theta_rad)});
    poses.push_back(std::move(at));
    obstacles.push_back(obstacles_at(scenario, snap.t_s));
    // Keyed by agent id; a snapshot without estimates leaves a null at its time.
    for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
      const std::string id = std::to_string(scenario.agents[i].config.id);
      if (!estimates.contains(id) && !snap.estimates.empty()) estimates[id] = json::array();
    }
  }
  for (std::size_t k = 0; k < log.maps.size(); ++k) {
    for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
      const std::string id = std::to_string(scenario.agents[i].config.id);
      if (!estimates.contains(id)) continue;
      const std::vector<std::vector<double>>& e = log.maps[k].estimates;
      estimates[id].push_back(i < e.size() ? encode_grid(e[i]) : json(nullptr));
    }
  }
  j["times"] = times;
  j["tags"] = tags;
  j["desired"] = desired;
  j["coverage"] = coverage;
  j["estimates"] = estimates;
  j["poses"] = poses;
  j["obstacles"] = obstacles;
  return j;
}

}  // namespace

nlohmann::json report_data(const Scenario& scenario, const RunLog& log, const nlohmann::json& summary) {
  json j;
  j["format"] = 1;
  j["max_points"] = kReportMaxPoints;
  j["scenario"] = scenario_json(scenario, log);
  j["summary"] = summary;
  j["metrics"] = metrics_json(log);
  json mode_names;
  // As estimate_error.png: the errors exist where the simulator sees the estimates of a coverage task.
  const bool estimates_known = log.inside_view && ctrl::is_time_varying(scenario.mission.task.kind);
  j["agents"] = agents_json(log, estimates_known, mode_names);
  j["mode_names"] = mode_names;
  j["energy_known"] = log.energy_known;
  j["connectivity"] = connectivity_json(log);
  j["maps"] = maps_json(scenario, log);
  // The trajectories are drawn over the first task map, with the obstacles at the run's end.
  j["trajectory_obstacles"] = obstacles_at(scenario, log.agents.empty() ? 0.0 : log.agents.back().t_s);
  return j;
}

}  // namespace dfcov::sim
