#include "result_arrays.hpp"

#include <pybind11/numpy.h>

#include <cstddef>
#include <limits>
#include <map>
#include <vector>

namespace py = pybind11;

namespace dfcov::python {

namespace {

using Column = py::array_t<double>;

Column column(const std::vector<double>& values) {
  return Column(static_cast<py::ssize_t>(values.size()), values.data());
}

// A row-major grid of rows × cols cells as a 2-D array (copied: the log may go away first).
Column grid(const std::vector<double>& cells, int rows, int cols) {
  Column out({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  if (cells.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)) {
    throw std::runtime_error("a map of " + std::to_string(cells.size()) + " cells does not fit the grid (" +
                             std::to_string(rows) + " x " + std::to_string(cols) + ")");
  }
  std::copy(cells.begin(), cells.end(), out.mutable_data());
  return out;
}

constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

struct TrackColumns {
  std::vector<double> t, x, y, theta, estimate_error, energy, speed_mps;
  py::list mode;
};

}  // namespace

py::dict metrics_arrays(const sim::RunLog& log) {
  const std::size_t n = log.metrics.size();
  std::vector<double> t(n), xi(n), xi_norm(n), covered(n), min_pair(n), min_obstacle(n), collisions(n),
      obstacle_collisions(n), xi_reachable(n), covered_reachable(n);
  for (std::size_t k = 0; k < n; ++k) {
    const sim::MetricsRow& row = log.metrics[k];
    t[k] = row.t_s;
    xi[k] = row.truth.xi;
    xi_norm[k] = row.xi_norm;
    covered[k] = row.truth.covered_fraction;
    min_pair[k] = row.truth.min_pair_distance_m;
    min_obstacle[k] = row.truth.min_obstacle_distance_m;
    collisions[k] = static_cast<double>(row.truth.collisions);
    obstacle_collisions[k] = static_cast<double>(row.truth.obstacle_collisions);
    xi_reachable[k] = row.truth.xi_reachable;
    covered_reachable[k] = row.truth.covered_fraction_reachable;
  }
  // The names and the order of metrics.csv's header, so code written against the CSV carries over.
  py::dict out;
  out["t"] = column(t);
  out["xi"] = column(xi);
  out["xi_norm"] = column(xi_norm);
  out["covered_fraction"] = column(covered);
  out["min_pair_distance"] = column(min_pair);
  out["min_obstacle_distance"] = column(min_obstacle);
  out["collisions"] = column(collisions);
  out["obstacle_collisions"] = column(obstacle_collisions);
  out["xi_reachable"] = column(xi_reachable);
  out["covered_fraction_reachable"] = column(covered_reachable);
  return out;
}

py::dict track_arrays(const sim::RunLog& log) {
  // Rows come grouped by time, agents in scenario order; split them per agent, keeping that order.
  std::map<std::uint16_t, TrackColumns> by_agent;
  for (const sim::AgentRow& row : log.agents) {
    TrackColumns& c = by_agent[row.id];
    c.t.push_back(row.t_s);
    c.x.push_back(row.pose.x_m);
    c.y.push_back(row.pose.y_m);
    c.theta.push_back(row.pose.theta_rad);
    c.mode.append(row.mode);
    c.estimate_error.push_back(log.inside_view ? row.estimate_error : kNotMeasured);
    c.energy.push_back(log.energy_known ? row.energy : kNotMeasured);
    c.speed_mps.push_back(row.speed_mps);
  }
  const py::object as_array = py::module_::import("numpy").attr("array");
  py::dict out;
  for (const std::uint16_t id : log.agent_ids) {
    TrackColumns& c = by_agent[id];
    py::dict track;
    track["t"] = column(c.t);
    track["x"] = column(c.x);
    track["y"] = column(c.y);
    track["theta"] = column(c.theta);
    track["mode"] = as_array(c.mode, py::arg("dtype") = py::str("U"));
    track["estimate_error"] = column(c.estimate_error);
    track["energy"] = column(c.energy);
    track["speed_mps"] = column(c.speed_mps);
    out[py::int_(id)] = track;
  }
  return out;
}

py::list map_arrays(const sim::Scenario& scenario, const sim::RunLog& log) {
  py::list out;
  for (const sim::MapSnapshot& snap : log.maps) {
    out.append(py::make_tuple(snap.t_s, grid(snap.desired, scenario.grid.rows, scenario.grid.cols),
                              grid(snap.coverage, scenario.grid.rows, scenario.grid.cols)));
  }
  return out;
}

py::list estimate_arrays(const sim::Scenario& scenario, const sim::RunLog& log) {
  py::list out;
  for (const sim::MapSnapshot& snap : log.maps) {
    if (snap.estimates.empty()) continue;
    py::dict by_agent;
    for (std::size_t i = 0; i < snap.estimates.size() && i < log.agent_ids.size(); ++i) {
      by_agent[py::int_(log.agent_ids[i])] = grid(snap.estimates[i], scenario.grid.rows, scenario.grid.cols);
    }
    out.append(py::make_tuple(snap.t_s, by_agent));
  }
  return out;
}

py::object connectivity_arrays(const sim::RunLog& log) {
  if (log.connectivity.empty()) return py::none();
  const std::size_t n = log.connectivity.size();
  const std::size_t agents = log.agent_ids.size();
  std::vector<double> t(n), lambda2(n), min_distance(n), max_distance(n);
  Column estimates({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(agents)});
  auto e = estimates.mutable_unchecked<2>();
  for (std::size_t k = 0; k < n; ++k) {
    const sim::ConnectivityRow& row = log.connectivity[k];
    t[k] = row.t_s;
    lambda2[k] = row.truth.lambda2;
    min_distance[k] = row.truth.min_distance_m;
    max_distance[k] = row.truth.max_distance_m;
    for (std::size_t i = 0; i < agents; ++i) {
      e(static_cast<py::ssize_t>(k), static_cast<py::ssize_t>(i)) =
          i < row.lambda2_estimates.size() ? row.lambda2_estimates[i] : kNotMeasured;
    }
  }
  py::dict out;
  out["t"] = column(t);
  out["lambda2_true"] = column(lambda2);
  out["min_distance_m"] = column(min_distance);
  out["max_distance_m"] = column(max_distance);
  out["lambda2_estimates"] = estimates;
  return out;
}

}  // namespace dfcov::python
