// The obstacle metrics of a whole in-process run (step_recorder, ground_truth, metrics.csv,
// summary.json): the distance to the nearest obstacle surface and the collisions are what a
// hand formula gives from the logged poses at every step, ξ and the covered share over the
// reachable cells are those of the logged maps restricted to the cells outside the static
// obstacle, and a run without obstacles reports the same numbers as before.
//
// The obstacles are a static square [8, 12]² and a circle of radius 0.5 crossing the map at
// 2 m/s along y = 16; agent 2 is a dead robot at (6.35, 16) from t = 0 (a live one would sense
// the circle and get out of its way), so the circle is within r_o = 0.5 of it exactly for t in
// (1.675, 2.675): the 20 steps from 1.70 to 2.65 s, none at a boundary.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "report/run_outputs.hpp"
#include "runner/in_process_runner.hpp"
#include "scenario/scenario.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Vec2;
using dfcov::sim::RunLog;
using dfcov::sim::Scenario;

const char* const kScenario = R"(name = "obstacle-metrics"
[world]
origin_m = [0.0, 0.0]
size_m = [20.0, 20.0]
cell_m = 0.5
[time]
duration_s = 4.0
period_s = 0.05
[task]
kind = "uniform"
[collision]
obstacle_safety_m = 0.5
obstacle_detection_m = 1.0
[[obstacles]]
kind = "rectangle"
min_m = [8.0, 8.0]
max_m = [12.0, 12.0]
[[obstacles]]
kind = "circle"
center_m = [2.0, 16.0]
radius_m = 0.5
velocity_mps = [2.0, 0.0]
[defaults]
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 2.0 }
[[agents]]
id = 1
start = [5.0, 5.0, 0.0]
[[agents]]
id = 2
start = [6.35, 16.0, 0.0]
gains = { coverage = 0.0 }
[[faults]]
kind = "agent_stops"
agent = 2
at_s = 0.0
)";

Scenario load(const std::string& text) {
  const dfcov::sim::ScenarioLoad loaded = dfcov::sim::load_scenario_text(text, "inline.toml");
  for (const auto& e : loaded.errors) print_error("%s\n", e.to_string().c_str());
  assert_true(loaded.scenario.has_value());
  return *loaded.scenario;
}

RunLog run(const Scenario& s) {
  dfcov::sim::InProcessResult result = dfcov::sim::run_in_process(s);
  assert_true(result.error.empty());
  return result.log;
}

// Signed distance to the square [8, 12]², written independently of the library.
double square_distance_m(const Vec2& q) {
  const double dx = std::fmax(8.0 - q.x(), q.x() - 12.0);
  const double dy = std::fmax(8.0 - q.y(), q.y() - 12.0);
  if (dx <= 0.0 && dy <= 0.0) return std::fmax(dx, dy);
  return std::hypot(std::fmax(dx, 0.0), std::fmax(dy, 0.0));
}

double circle_distance_m(const Vec2& q, double t_s) { return (q - Vec2(2.0 + 2.0 * t_s, 16.0)).norm() - 0.5; }

bool reachable(const dfcov::GridSpec& g, std::size_t cell) {
  const Vec2 c = g.cell_centre(static_cast<std::int32_t>(cell % static_cast<std::size_t>(g.cols)),
                               static_cast<std::int32_t>(cell / static_cast<std::size_t>(g.cols)));
  return !(c.x() > 8.0 && c.x() < 12.0 && c.y() > 8.0 && c.y() < 12.0);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void distances_and_collisions_follow_the_poses(void** /*state*/) {
  const Scenario s = load(kScenario);
  const RunLog log = run(s);
  const std::size_t n = s.agents.size();
  assert_int_equal(log.metrics.size(), 81);
  assert_int_equal(log.agents.size(), 81 * n);
  std::int64_t collisions = 0;
  int agent2_collisions = 0;
  double closest = INFINITY;
  for (std::size_t k = 0; k < log.metrics.size(); ++k) {
    const double t = log.metrics[k].t_s;
    double nearest = INFINITY;
    int here = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const dfcov::sim::AgentRow& row = log.agents[k * n + i];
      assert_close(row.t_s, t, 1e-12, 0.0);
      const Vec2 q = row.pose.position();
      const double d = std::fmin(square_distance_m(q), circle_distance_m(q, t));
      nearest = std::fmin(nearest, d);
      here += d < 0.5 ? 1 : 0;
      if (i == 1 && d < 0.5) ++agent2_collisions;
    }
    assert_close(log.metrics[k].truth.min_obstacle_distance_m, nearest, 1e-9, 0.0);
    assert_int_equal(log.metrics[k].truth.obstacle_collisions, here);
    collisions += here;
    closest = std::fmin(closest, nearest);
  }
  assert_int_equal(agent2_collisions, 20);
  assert_int_equal(log.obstacle_collision_agent_steps, collisions);  // every step is logged here
  assert_close(log.min_obstacle_distance_m, closest, 1e-9, 0.0);
  assert_true(log.min_obstacle_distance_m < 0.0);  // the circle ran over agent 2's centre
}

void reachable_metrics_leave_out_the_static_obstacle(void** /*state*/) {
  const Scenario s = load(kScenario);
  const RunLog log = run(s);
  const dfcov::GridSpec& g = s.grid;
  assert_int_equal(log.maps.size(), 4);
  for (const dfcov::sim::MapSnapshot& snap : log.maps) {
    const dfcov::sim::MetricsRow* row = nullptr;
    for (const auto& m : log.metrics) {
      if (std::fabs(m.t_s - snap.t_s) < 1e-9) row = &m;
    }
    assert_non_null(row);
    double xi = 0.0;
    std::size_t cells = 0;
    std::size_t met = 0;
    for (std::size_t c = 0; c < g.cell_count(); ++c) {
      if (!reachable(g, c)) continue;
      const double cost = dfcov::ctrl::cell_cost(s.mission.cost, snap.desired[c], snap.coverage[c]).cost;
      xi += cost * g.cell_area_m2();
      ++cells;
      met += cost == 0.0 ? 1 : 0;
    }
    assert_int_equal(cells, 1600 - 64);  // 8 × 8 cell centres inside [8, 12]²
    assert_close(row->truth.xi_reachable, xi, 0.0, 1e-12);
    assert_close(row->truth.covered_fraction_reachable, static_cast<double>(met) / static_cast<double>(cells), 0.0,
                 1e-15);
    assert_true(row->truth.xi_reachable < row->truth.xi);  // the square's cells carry error too
  }
}

void outputs_carry_the_obstacle_metrics(void** /*state*/) {
  const Scenario s = load(kScenario);
  const RunLog log = run(s);
  char pattern[] = "/tmp/dfcov-obstacle-metrics-XXXXXX";
  const char* dir = mkdtemp(pattern);
  assert_non_null(dir);
  const dfcov::sim::WrittenOutputs out = dfcov::sim::write_run_outputs(s, log, dir);
  assert_true(out.error.empty());
  const std::string summary = read_file(std::string(dir) + "/summary.json");
  char expected[96];
  std::snprintf(expected, sizeof expected, "\"collision_agent_steps\": %lld",
                static_cast<long long>(log.obstacle_collision_agent_steps));
  assert_non_null(std::strstr(summary.c_str(), expected));
  assert_non_null(std::strstr(summary.c_str(), "\"reachable_cells\": 1536"));
  assert_non_null(std::strstr(summary.c_str(), "\"cells\": 1600"));
  assert_non_null(std::strstr(summary.c_str(), "\"moving\": 1"));
  assert_non_null(std::strstr(summary.c_str(), "\"speed_bound_mps\": 2.0"));
  const std::string metrics = read_file(std::string(dir) + "/metrics.csv");
  // The row at t = 2 (agent 2 inside the circle's reach): 1 obstacle collision, column 8.
  const std::size_t at = metrics.find("\n2,");
  assert_true(at != std::string::npos);
  std::string row = metrics.substr(at + 1, metrics.find('\n', at + 1) - at - 1);
  int commas = 0;
  std::size_t field = 0;
  for (std::size_t i = 0; i < row.size() && commas < 7; ++i) {
    if (row[i] == ',') {
      ++commas;
      field = i + 1;
    }
  }
  assert_int_equal(std::atoi(row.c_str() + field), 1);
  std::filesystem::remove_all(dir);
}

void without_obstacles_nothing_changes(void** /*state*/) {
  std::string text = kScenario;
  const std::size_t from = text.find("[collision]");
  const std::size_t to = text.find("[defaults]");
  text.erase(from, to - from);
  const Scenario s = load(text);
  assert_true(s.obstacles.empty());
  const RunLog log = run(s);
  for (const dfcov::sim::MetricsRow& row : log.metrics) {
    assert_true(std::isinf(row.truth.min_obstacle_distance_m));
    assert_int_equal(row.truth.obstacle_collisions, 0);
    assert_true(row.truth.xi_reachable == row.truth.xi);
    assert_true(row.truth.covered_fraction_reachable == row.truth.covered_fraction);
  }
  assert_true(std::isinf(log.min_obstacle_distance_m));
  char pattern[] = "/tmp/dfcov-obstacle-metrics-XXXXXX";
  const char* dir = mkdtemp(pattern);
  assert_non_null(dir);
  assert_true(dfcov::sim::write_summary_json(s, log, std::string(dir) + "/summary.json").empty());
  assert_non_null(std::strstr(read_file(std::string(dir) + "/summary.json").c_str(), "\"obstacles\": null"));
  std::filesystem::remove_all(dir);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(distances_and_collisions_follow_the_poses),
      cmocka_unit_test(reachable_metrics_leave_out_the_static_obstacle),
      cmocka_unit_test(outputs_carry_the_obstacle_metrics),
      cmocka_unit_test(without_obstacles_nothing_changes),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
