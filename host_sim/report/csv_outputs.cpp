#include <cmath>
#include <cstdio>
#include <fstream>

#include "report/run_outputs.hpp"

namespace dfcov::sim {

namespace {
// Fixed formatting so that two runs of the same scenario give byte-identical files.
std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}
}  // namespace

std::string write_metrics_csv(const RunLog& log, const std::string& path) {
  std::ofstream out(path);
  if (!out) return "cannot write " + path;
  out << "t,xi,xi_norm,covered_fraction,min_pair_distance,min_obstacle_distance,collisions,"
         "obstacle_collisions,xi_reachable,covered_fraction_reachable\n";
  for (const MetricsRow& row : log.metrics) {
    out << number(row.t_s) << ',' << number(row.truth.xi) << ',' << number(row.xi_norm) << ','
        << number(row.truth.covered_fraction) << ',' << number(row.truth.min_pair_distance_m) << ','
        << number(row.truth.min_obstacle_distance_m) << ',' << row.truth.collisions << ','
        << row.truth.obstacle_collisions << ',' << number(row.truth.xi_reachable) << ','
        << number(row.truth.covered_fraction_reachable) << '\n';
  }
  return out ? std::string() : "error while writing " + path;
}

std::string write_agents_csv(const RunLog& log, const std::string& path) {
  std::ofstream out(path);
  if (!out) return "cannot write " + path;
  out << "t,id,x,y,theta,mode,estimate_error\n";
  for (const AgentRow& row : log.agents) {
    out << number(row.t_s) << ',' << row.id << ',' << number(row.pose.x_m) << ','
        << number(row.pose.y_m) << ',' << number(row.pose.theta_rad) << ',' << row.mode << ','
        << (log.inside_view ? number(row.estimate_error) : std::string()) << '\n';
  }
  return out ? std::string() : "error while writing " + path;
}

std::string write_connectivity_csv(const RunLog& log, const std::string& path) {
  std::ofstream out(path);
  if (!out) return "cannot write " + path;
  // A value that does not exist (no estimate, no second agent alive) is an empty cell.
  const auto cell = [](double v) { return std::isnan(v) ? std::string() : number(v); };
  out << "t,lambda2_true,min_distance_m,max_distance_m";
  for (const std::uint16_t id : log.agent_ids) out << ",lambda2_estimate_" << id;
  out << '\n';
  for (const ConnectivityRow& row : log.connectivity) {
    out << number(row.t_s) << ',' << cell(row.truth.lambda2) << ',' << cell(row.truth.min_distance_m) << ','
        << cell(row.truth.max_distance_m);
    for (const double estimate : row.lambda2_estimates) out << ',' << cell(estimate);
    out << '\n';
  }
  return out ? std::string() : "error while writing " + path;
}

}  // namespace dfcov::sim
