// The obstacle part of the scenario format (docs/scenario-format.md, [[obstacles]],
// [obstacles_defaults], the obstacle radii of [collision] and each agent's sensor): a file
// with every key reads to exactly its values, the defaults hold when keys are left out, and
// every class of mistake is reported at its file, line and column.
//
// Each broken file is kBase with a few lines after it, so the line of a problem is known; the
// column is where the offending value starts on that line (column_of), asserted exactly.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

// CMocka needs these four before its own header, which (Debian 1.1.5) lacks extern "C".
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
extern "C" {
#include <cmocka.h>
}

namespace {

using dfcov::kPi;
using dfcov::Vec2;
using dfcov::sim::load_scenario_text;
using dfcov::sim::MotionKind;
using dfcov::sim::Scenario;
using dfcov::sim::ScenarioError;
using dfcov::sim::ScenarioLoad;
using dfcov::sim::ShapeKind;

const char* const kInline = "inline.toml";

// Lines 1–14; whatever a test adds starts at line 15.
const std::string kBase = R"(name = "obstacles"
[world]
origin_m = [0.0, 0.0]
size_m = [20.0, 20.0]
cell_m = 0.5
[time]
duration_s = 9.0
period_s = 0.05
[task]
kind = "uniform"
[[agents]]
id = 1
start = [2.0, 2.0, 0.0]
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 2.0 }
)";

ScenarioLoad load_tail(const std::string& tail) { return load_scenario_text(kBase + tail, kInline); }

// 1-based column of `needle` on 1-based line `line` of kBase + tail.
int column_of(const std::string& tail, int line, const std::string& needle) {
  const std::string text = kBase + tail;
  std::size_t begin = 0;
  for (int i = 1; i < line; ++i) begin = text.find('\n', begin) + 1;
  const std::string row = text.substr(begin, text.find('\n', begin) - begin);
  const std::size_t at = row.find(needle);
  return at == std::string::npos ? -1 : static_cast<int>(at) + 1;
}

void print_errors(const ScenarioLoad& load) {
  for (const ScenarioError& e : load.errors) print_message("  %s\n", e.to_string().c_str());
}

void check_valid(const ScenarioLoad& load, const char* file, int line) {
  if (load.errors.empty() && load.scenario.has_value()) return;
  print_message("expected a valid scenario, got %zu error(s):\n", load.errors.size());
  print_errors(load);
  _fail(file, line);
}
#define assert_valid(load) check_valid((load), __FILE__, __LINE__)

// Exactly one error, at line:column, containing `needle`.
void check_only_error(const ScenarioLoad& load, int line, int column, const std::string& needle, const char* file,
                      int src_line) {
  if (load.errors.size() == 1 && !load.scenario && load.errors[0].file == kInline && load.errors[0].line == line &&
      load.errors[0].column == column && load.errors[0].message.find(needle) != std::string::npos) {
    return;
  }
  print_message("expected one error at %d:%d containing \"%s\"; got %zu:\n", line, column, needle.c_str(),
                load.errors.size());
  print_errors(load);
  _fail(file, src_line);
}
#define assert_only_error(load, line, column, needle) \
  check_only_error((load), (line), (column), (needle), __FILE__, __LINE__)

void check_near(double actual, double expected, const char* text, const char* file, int line) {
  if (std::fabs(actual - expected) <= 1e-12 * (1.0 + std::fabs(expected))) return;
  print_message("%s = %.17g, expected %.17g\n", text, actual, expected);
  _fail(file, line);
}
#define assert_near(actual, expected) check_near((actual), (expected), #actual, __FILE__, __LINE__)

// ---------------------------------------------------------------------------------------
// Valid files

void every_obstacle_key_is_read(void** /*state*/) {
  const std::string tail = R"([collision]
obstacle_safety_m = 0.3
obstacle_detection_m = 1.2
[obstacles_defaults]
speed_bound_mps = 0.8
[[obstacles]]
kind = "circle"
center_m = [10.0, 10.0]
radius_m = 1.5
[[obstacles]]
kind = "rectangle"
min_m = [14.0, 2.0]
max_m = [18.0, 4.0]
angle_deg = 90.0
[[obstacles]]
kind = "polygon"
points_m = [[5.0, 14.0], [8.0, 14.0], [6.0, 17.0]]
[[obstacles]]
kind = "circle"
center_m = [15.0, 15.0]
radius_m = 0.5
velocity_mps = [0.3, -0.4]
[[obstacles]]
kind = "rectangle"
min_m = [2.0, 8.0]
max_m = [3.0, 9.0]
path_m = [[2.5, 8.5], [6.5, 8.5], [6.5, 11.5]]
speed_mps = 0.6
)";
  const ScenarioLoad load = load_tail(tail);
  assert_valid(load);
  const Scenario& s = *load.scenario;
  assert_near(s.obstacle_radii.safety_m, 0.3);
  assert_near(s.obstacle_radii.detection_m, 1.2);
  assert_near(s.obstacle_speed_bound_mps, 0.8);
  assert_int_equal(s.obstacles.size(), 5);

  assert_int_equal(s.obstacles[0].shape.kind, ShapeKind::circle);
  assert_near(s.obstacles[0].shape.centre_m.x(), 10.0);
  assert_near(s.obstacles[0].shape.centre_m.y(), 10.0);
  assert_near(s.obstacles[0].shape.radius_m, 1.5);
  assert_true(s.obstacles[0].is_static());

  // Turned a quarter about its centre (16, 3): x in [15, 17], y in [1, 5].
  const std::vector<Vec2>& r = s.obstacles[1].shape.vertices_m;
  assert_int_equal(s.obstacles[1].shape.kind, ShapeKind::polygon);
  assert_int_equal(r.size(), 4);
  const Vec2 expected_corners[] = {Vec2(17.0, 1.0), Vec2(17.0, 5.0), Vec2(15.0, 5.0), Vec2(15.0, 1.0)};
  for (std::size_t k = 0; k < 4; ++k) assert_true((r[k] - expected_corners[k]).norm() < 1e-12);

  assert_int_equal(s.obstacles[2].shape.vertices_m.size(), 3);
  assert_near(s.obstacles[2].shape.vertices_m[2].y(), 17.0);

  assert_int_equal(s.obstacles[3].motion.kind, MotionKind::velocity);
  assert_near(s.obstacles[3].motion.velocity_mps.x(), 0.3);
  assert_near(s.obstacles[3].motion.velocity_mps.y(), -0.4);
  assert_int_equal(s.obstacles[4].motion.kind, MotionKind::path);
  assert_int_equal(s.obstacles[4].motion.path_m.size(), 3);
  assert_near(s.obstacles[4].motion.path_m[2].y(), 11.5);
  assert_near(s.obstacles[4].motion.speed_mps, 0.6);
}

void without_obstacles_the_defaults_hold(void** /*state*/) {
  ScenarioLoad load = load_tail("");
  assert_valid(load);
  const Scenario& s = *load.scenario;
  assert_true(s.obstacles.empty());
  assert_near(s.obstacle_speed_bound_mps, 0.0);
  assert_near(s.obstacle_radii.safety_m, 0.5);
  assert_near(s.obstacle_radii.detection_m, 1.0);
  const dfcov::sim::SensorSpec& sensor = s.agents[0].sensor;
  assert_int_equal(sensor.beams, 16);
  assert_near(sensor.fov_deg, 360.0);
  assert_near(sensor.range_m, 5.0);
  assert_near(sensor.rate_hz, 10.0);
  assert_near(sensor.noise_m, 0.01);
  assert_int_equal(sensor.seed, 1);

  // Without [obstacles_defaults] the bound is the fastest obstacle's speed.
  load = load_tail("[[obstacles]]\nkind = \"circle\"\ncenter_m = [10.0, 10.0]\nradius_m = 1.0\nvelocity_mps = [0.3, 0.4]\n"
                   "[[obstacles]]\nkind = \"circle\"\ncenter_m = [15.0, 10.0]\nradius_m = 1.0\n"
                   "path_m = [[15.0, 10.0], [15.0, 12.0]]\nspeed_mps = 0.2\n");
  assert_valid(load);
  assert_near(load.scenario->obstacle_speed_bound_mps, 0.5);
}

// The sensor merges key by key over [defaults].sensor, like limits and gains.
void sensor_merges_with_defaults(void** /*state*/) {
  const std::string text = R"(name = "sensors"
[world]
origin_m = [0.0, 0.0]
size_m = [20.0, 20.0]
cell_m = 0.5
[time]
duration_s = 9.0
period_s = 0.05
[task]
kind = "uniform"
[defaults]
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 2.0 }
sensor = { beams = 8, range_m = 4.0, seed = 9 }
[[agents]]
id = 1
start = [2.0, 2.0, 0.0]
[[agents]]
id = 2
start = [6.0, 2.0, 0.0]
sensor = { beams = 32, fov_deg = 180.0, rate_hz = 20.0, noise_m = 0.0 }
)";
  const ScenarioLoad load = load_scenario_text(text, kInline);
  assert_valid(load);
  const dfcov::sim::SensorSpec& a = load.scenario->agents[0].sensor;
  assert_int_equal(a.beams, 8);
  assert_near(a.fov_deg, 360.0);
  assert_near(a.range_m, 4.0);
  assert_near(a.rate_hz, 10.0);
  assert_int_equal(a.seed, 9);
  const dfcov::sim::SensorSpec& b = load.scenario->agents[1].sensor;
  assert_int_equal(b.beams, 32);
  assert_near(b.fov_deg, 180.0);
  assert_near(b.range_m, 4.0);
  assert_near(b.rate_hz, 20.0);
  assert_near(b.noise_m, 0.0);
  assert_int_equal(b.seed, 9);
}

// The documentation's complete example holds every obstacle key; its comments hold.
void documented_example_has_the_obstacles(void** /*state*/) {
  std::ifstream doc(DFCOV_SCENARIO_FORMAT_DOC);
  assert_true(doc.good());
  std::stringstream all;
  all << doc.rdbuf();
  const std::string text = all.str();
  const std::size_t begin = text.find("```toml\n") + 8;
  const ScenarioLoad load = load_scenario_text(text.substr(begin, text.find("```", begin) - begin), "example.toml");
  assert_valid(load);
  const Scenario& s = *load.scenario;
  assert_int_equal(s.obstacles.size(), 3);
  assert_true(s.obstacles[0].is_static());
  assert_int_equal(s.obstacles[1].motion.kind, MotionKind::velocity);
  assert_int_equal(s.obstacles[2].motion.kind, MotionKind::path);
  assert_near(s.obstacle_speed_bound_mps, 0.5);
  assert_near(s.obstacle_radii.safety_m, 0.4);
  assert_near(s.obstacle_radii.detection_m, 1.2);
  assert_int_equal(s.agents[0].sensor.beams, 16);
  assert_int_equal(s.agents[1].sensor.beams, 8);  // "the rest of its sensor from [defaults]"
  assert_near(s.agents[1].sensor.fov_deg, 180.0);
  assert_near(s.agents[1].sensor.range_m, 5.0);
}

// ---------------------------------------------------------------------------------------
// Broken shapes

// One circle at lines 15–18 with `line` (17 or 18) replaced.
std::string circle_with(const std::string& centre_line, const std::string& radius_line) {
  return "[[obstacles]]\nkind = \"circle\"\n" + centre_line + "\n" + radius_line + "\n";
}

void bad_shapes_are_reported_at_their_values(void** /*state*/) {
  std::string t = "[[obstacles]]\nkind = \"square\"\n";
  assert_only_error(load_tail(t), 16, 8, "obstacles[0].kind: must be one of \"circle\", \"rectangle\", \"polygon\", got \"square\"");

  t = circle_with("center_m = [10.0, 10.0]", "radius_m = -1.0");
  assert_only_error(load_tail(t), 18, 12, "obstacles[0].radius_m: must be > 0, got -1");

  t = circle_with("center_m = [nan, 10.0]", "radius_m = 1.0");
  assert_only_error(load_tail(t), 17, column_of(t, 17, "nan"), "obstacles[0].center_m[0]: must be a finite number, got nan");

  t = circle_with("center_m = [10.0, 10.0]", "radius_m = inf");
  assert_only_error(load_tail(t), 18, 12, "obstacles[0].radius_m: must be a finite number, got inf");

  t = circle_with("center_m = [10.0]", "radius_m = 1.0");
  assert_only_error(load_tail(t), 17, 12, "obstacles[0].center_m: expected 2 numbers, got 1");

  t = circle_with("center_m = [10.0, 10.0]", "radius_mm = 1.0");
  ScenarioLoad load = load_tail(t);
  assert_int_equal(load.errors.size(), 2);  // the typo, and the radius it leaves missing
  assert_string_equal(load.errors[0].message.c_str(), "missing required key 'radius_m' in obstacles[0]");
  assert_int_equal(load.errors[0].line, 15);
  assert_true(load.errors[1].message.find("unknown key 'radius_mm' in obstacles[0] (did you mean 'radius_m'?)") == 0);
  assert_int_equal(load.errors[1].line, 18);

  t = circle_with("center_m = [10.0, 10.0]", "radius_m = 1.0\npoints_m = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]");
  assert_only_error(load_tail(t), 19, 1, "unknown key 'points_m' in obstacles[0]: not a key of kind = \"circle\"");

  t = "[[obstacles]]\nkind = \"rectangle\"\nmin_m = [4.0, 4.0]\nmax_m = [6.0, 4.0]\n";
  assert_only_error(load_tail(t), 18, 9, "obstacles[0].max_m: must be above and to the right of min_m (4, 4), got (6, 4)");

  t = "[[obstacles]]\nkind = \"rectangle\"\nmin_m = [4.0, 4.0]\nmax_m = [6.0, 5.0]\nangle_deg = \"30\"\n";
  assert_only_error(load_tail(t), 19, 13, "obstacles[0].angle_deg: expected a number, got a string");
}

void bad_polygons(void** /*state*/) {
  std::string t = "[[obstacles]]\nkind = \"polygon\"\npoints_m = [[0.0, 0.0], [1.0, 0.0]]\n";
  assert_only_error(load_tail(t), 17, 12, "obstacles[0].points_m: expected at least 3 points, got 2");

  t = "[[obstacles]]\nkind = \"polygon\"\npoints_m = [[10.0, 10.0], [12.0, 12.0], [12.0, 10.0], [10.0, 12.0]]\n";
  assert_only_error(load_tail(t), 17, 12,
                    "obstacles[0].points_m: is not a simple polygon: its edge from point 0 and its edge from point "
                    "2 meet or overlap");

  t = "[[obstacles]]\nkind = \"polygon\"\npoints_m = [[10.0, 10.0], [12.0, 10.0], [12.0, 12.0], [12.0, 10.0]]\n";
  assert_only_error(load_tail(t), 17, 12, "obstacles[0].points_m: points 1 and 3 are the same point");

  t = "[[obstacles]]\nkind = \"polygon\"\npoints_m = [[10.0, 10.0], [12.0, 10.0], [14.0, 10.0]]\n";
  assert_only_error(load_tail(t), 17, 12, "is not a simple polygon");

  t = "[[obstacles]]\nkind = \"polygon\"\npoints_m = [[10.0, 10.0], [12.0], [12.0, 12.0]]\n";
  assert_only_error(load_tail(t), 17, column_of(t, 17, "[12.0]"), "obstacles[0].points_m[1]: expected [x, y], got 1 numbers");

  t = "[[obstacles]]\nkind = \"polygon\"\npoints_m = [[10.0, 10.0], [12.0, nan], [12.0, 12.0]]\n";
  assert_only_error(load_tail(t), 17, column_of(t, 17, "nan"), "obstacles[0].points_m[1][1]: must be a finite number, got nan");

  t = "[[obstacles]]\nkind = \"polygon\"\npoints_m = 3\n";
  assert_only_error(load_tail(t), 17, 12, "obstacles[0].points_m: expected an array of [x, y] points, got an integer");
}

// ---------------------------------------------------------------------------------------
// Broken motion

void bad_motion(void** /*state*/) {
  const std::string circle = "[[obstacles]]\nkind = \"circle\"\ncenter_m = [10.0, 10.0]\nradius_m = 1.0\n";  // 15–18
  std::string t = circle + "velocity_mps = [0.1, 0.0]\npath_m = [[10.0, 10.0], [12.0, 10.0]]\nspeed_mps = 0.5\n";
  ScenarioLoad load = load_tail(t);
  assert_true(load.errors.size() >= 1);
  assert_int_equal(load.errors[0].line, 20);
  assert_true(load.errors[0].message.find("obstacles[0].path_m: an obstacle moves either with velocity_mps or along "
                                          "path_m, not both") == 0);

  t = circle + "path_m = [[10.0, 10.0], [12.0, 10.0]]\n";
  assert_only_error(load_tail(t), 15, 1, "missing required key 'speed_mps' in obstacles[0] (the speed along path_m)");

  t = circle + "path_m = [[10.0, 10.0], [12.0, 10.0]]\nspeed_mps = 0.0\n";
  assert_only_error(load_tail(t), 20, 13, "obstacles[0].speed_mps: must be > 0, got 0");

  t = circle + "path_m = [[10.0, 10.0], [10.0, 10.0]]\nspeed_mps = 1.0\n";
  assert_only_error(load_tail(t), 19, 10, "obstacles[0].path_m: its points must not all be the same point");

  t = circle + "path_m = [[10.0, 10.0]]\nspeed_mps = 1.0\n";
  assert_only_error(load_tail(t), 19, 10, "obstacles[0].path_m: expected at least 2 points, got 1");

  t = circle + "speed_mps = 1.0\n";
  assert_only_error(load_tail(t), 19, 13, "obstacles[0].speed_mps: only used with path_m");

  t = circle + "velocity_mps = [0.0, 0.0]\n";
  assert_only_error(load_tail(t), 19, 16, "obstacles[0].velocity_mps: must not be [0, 0]");

  t = circle + "velocity_mps = [0.1, 0.0]\nspeed_mps = 1.0\n";
  assert_only_error(load_tail(t), 20, 13, "obstacles[0].speed_mps: only used with path_m (velocity_mps sets the speed)");

  // A bouncing circle that sticks out of the world (x up to 20.5 in a world up to 20).
  t = "[[obstacles]]\nkind = \"circle\"\ncenter_m = [19.5, 10.0]\nradius_m = 1.0\nvelocity_mps = [0.1, 0.0]\n";
  assert_only_error(load_tail(t), 19, 16,
                    "obstacles[0].velocity_mps: an obstacle that bounces off the world's boundary must start inside "
                    "the world, but its shape spans x in [18.5, 20.5]");
  // A path obstacle may go anywhere.
  t = "[[obstacles]]\nkind = \"circle\"\ncenter_m = [19.5, 10.0]\nradius_m = 1.0\n"
      "path_m = [[0.0, 0.0], [5.0, 0.0]]\nspeed_mps = 0.5\n";
  assert_valid(load_tail(t));
}

void speed_above_the_bound(void** /*state*/) {
  const std::string t = "[obstacles_defaults]\nspeed_bound_mps = 0.4\n"
                        "[[obstacles]]\nkind = \"circle\"\ncenter_m = [10.0, 10.0]\nradius_m = 1.0\nvelocity_mps = [0.3, 0.4]\n"
                        "[[obstacles]]\nkind = \"circle\"\ncenter_m = [14.0, 10.0]\nradius_m = 1.0\n"
                        "path_m = [[0.0, 0.0], [1.0, 0.0]]\nspeed_mps = 0.4\n";
  assert_only_error(load_tail(t), 21, 16,
                    "obstacles[0].velocity_mps: a speed of 0.5 m/s is above obstacles_defaults.speed_bound_mps = 0.4 m/s");
  assert_only_error(load_tail("[obstacles_defaults]\nspeed_bound_mps = -1.0\n"), 16, 19,
                    "obstacles_defaults.speed_bound_mps: must be ≥ 0, got -1");
  assert_only_error(load_tail("[obstacles_defaults]\nspeed_bound = 1.0\n"), 16, 1,
                    "unknown key 'speed_bound' in obstacles_defaults (did you mean 'speed_bound_mps'?)");
  assert_only_error(load_scenario_text("obstacles = 3\n" + kBase, kInline), 1, 13,
                    "obstacles: expected an array of tables ([[obstacles]]), got an integer");
}

// ---------------------------------------------------------------------------------------
// Agents against obstacles, radii, sensors

void agents_may_not_start_inside_or_near_an_obstacle(void** /*state*/) {
  // The agent starts at (2, 2); r_o is 0.5 by default.
  std::string t = "[[obstacles]]\nkind = \"rectangle\"\nmin_m = [1.0, 1.0]\nmax_m = [3.0, 3.0]\n";
  assert_only_error(load_tail(t), 13, 9, "agents[0].start: (2, 2) is inside obstacles[0] (line 15)");

  t = "[[obstacles]]\nkind = \"circle\"\ncenter_m = [5.0, 5.0]\nradius_m = 1.0\n"
      "[[obstacles]]\nkind = \"circle\"\ncenter_m = [2.0, 3.4]\nradius_m = 1.0\n";
  assert_only_error(load_tail(t), 13, 9,
                    "agents[0].start: (2, 2) is 0.4 m from obstacles[1] (line 19); an agent must start more than "
                    "collision.obstacle_safety_m = 0.5 m from every obstacle");
  // 0.6 m off is fine; with r_o = 0.7 it is not.
  t = "[[obstacles]]\nkind = \"circle\"\ncenter_m = [2.0, 3.6]\nradius_m = 1.0\n";
  assert_valid(load_tail(t));
  assert_only_error(load_tail("[collision]\nobstacle_safety_m = 0.7\nobstacle_detection_m = 1.5\n" + t), 13, 9,
                    "is 0.6 m from obstacles[0] (line 18)");
  // A moving obstacle counts where it is at t = 0.
  t = "[[obstacles]]\nkind = \"circle\"\ncenter_m = [2.0, 3.2]\nradius_m = 1.0\nvelocity_mps = [1.0, 0.0]\n";
  assert_only_error(load_tail(t), 13, 9, "is 0.2 m from obstacles[0]");
}

void obstacle_radii_are_checked(void** /*state*/) {
  assert_only_error(load_tail("[collision]\nobstacle_safety_m = 1.0\nobstacle_detection_m = 1.0\n"), 17, 24,
                    "collision.obstacle_detection_m: must be greater than obstacle_safety_m (1 m), got 1");
  assert_only_error(load_tail("[collision]\nobstacle_safety_m = 0.0\n"), 16, 21,
                    "collision.obstacle_safety_m: must be > 0, got 0");
  // A default nobody wrote is named as such.
  assert_only_error(load_tail("[collision]\nobstacle_safety_m = 2.0\n"), 15, 1,
                    "collision.obstacle_detection_m: must be greater than obstacle_safety_m (2 m), got 1 (the default)");
  assert_only_error(load_tail("[collision]\nobstacle_safety_m = nan\n"), 16, 21,
                    "collision.obstacle_safety_m: must be a finite number, got nan");
  assert_only_error(load_tail("[collision]\nobstacle_safty_m = 0.2\n"), 16, 1,
                    "unknown key 'obstacle_safty_m' in collision (did you mean 'obstacle_safety_m'?)");
}

// kBase's agent with `sensor = {...}` in line 15 of its own table.
std::string agent_sensor(const std::string& sensor) { return "sensor = " + sensor + "\n"; }

void bad_sensor_values(void** /*state*/) {
  std::string t = agent_sensor("{ beams = 40 }");
  assert_only_error(load_tail(t), 15, 20, "agents[0].sensor.beams: must be an integer in 1..32 (ctrl::kMaxScanBeams), got 40");
  t = agent_sensor("{ beams = 2.0 }");
  assert_only_error(load_tail(t), 15, 20, "agents[0].sensor.beams: expected an integer, got a floating-point number");
  t = agent_sensor("{ fov_deg = 400.0 }");
  assert_only_error(load_tail(t), 15, 22, "agents[0].sensor.fov_deg: must be in (0, 360] degrees, got 400");
  t = agent_sensor("{ range_m = 0.0 }");
  assert_only_error(load_tail(t), 15, 22, "agents[0].sensor.range_m: must be > 0, got 0");
  t = agent_sensor("{ rate_hz = -1.0 }");
  assert_only_error(load_tail(t), 15, 22, "agents[0].sensor.rate_hz: must be > 0, got -1");
  t = agent_sensor("{ noise_m = -0.1 }");
  assert_only_error(load_tail(t), 15, 22, "agents[0].sensor.noise_m: must be ≥ 0, got -0.1");
  t = agent_sensor("{ seed = -3 }");
  assert_only_error(load_tail(t), 15, 19, "agents[0].sensor.seed: must be an integer ≥ 0, got -3");
  t = agent_sensor("{ beamz = 3 }");
  assert_only_error(load_tail(t), 15, 12, "unknown key 'beamz' in agents[0].sensor (did you mean 'beams'?)");
  t = agent_sensor("3");
  assert_only_error(load_tail(t), 15, 10, "agents[0].sensor: expected a table, got an integer");
}

// With obstacles, the sensor must see at least R_o, at most once a period, and far enough for
// an obstacle to be seen before it is within R_o.
void sensor_rules_with_obstacles(void** /*state*/) {
  const std::string obstacle = "[[obstacles]]\nkind = \"circle\"\ncenter_m = [10.0, 10.0]\nradius_m = 1.0\n";
  std::string t = agent_sensor("{ range_m = 0.8 }") + obstacle;
  assert_only_error(load_tail(t), 15, 22,
                    "agents[0].sensor.range_m: must be ≥ collision.obstacle_detection_m = 1 m: the obstacle barrier "
                    "acts that far, so the sensor must see that far, got 0.8");
  t = agent_sensor("{ rate_hz = 25.0 }") + obstacle;
  assert_only_error(load_tail(t), 15, 22,
                    "agents[0].sensor.rate_hz: must be ≤ 1/time.period_s = 20 Hz (one scan a control period at most), got 25");
  // 1 m/s agent, obstacles still: 1 + 1·(1/2 + 0.05) = 1.55 m needed at 2 Hz.
  t = agent_sensor("{ range_m = 1.5, rate_hz = 2.0 }") + obstacle;
  assert_only_error(load_tail(t), 15, 22, "= 1 + 0.55 = 1.55 m, so that an obstacle is seen before it is within "
                                          "obstacle_detection_m, got 1.5");
  t = agent_sensor("{ range_m = 1.55, rate_hz = 2.0 }") + obstacle;
  assert_valid(load_tail(t));
  // The obstacles' speed bound counts: 0.5 m/s more needs 1 + 1.5·0.55 = 1.825 m.
  t = agent_sensor("{ range_m = 1.8, rate_hz = 2.0 }") + "[obstacles_defaults]\nspeed_bound_mps = 0.5\n" + obstacle;
  assert_only_error(load_tail(t), 15, 22, "= 1 + 0.825 = 1.825 m");
  // Without obstacles none of this is judged.
  assert_valid(load_tail(agent_sensor("{ range_m = 0.8, rate_hz = 25.0 }")));
}

// A problem in [defaults].sensor is reported once, at its line in [defaults].
void sensor_error_in_defaults_is_reported_once(void** /*state*/) {
  const std::string text = R"(name = "sensors"
[world]
origin_m = [0.0, 0.0]
size_m = [20.0, 20.0]
cell_m = 0.5
[time]
duration_s = 9.0
period_s = 0.05
[task]
kind = "uniform"
[defaults]
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 2.0 }
sensor = { range_m = -2.0 }
[[agents]]
id = 1
start = [2.0, 2.0, 0.0]
[[agents]]
id = 2
start = [6.0, 2.0, 0.0]
)";
  const ScenarioLoad load = load_scenario_text(text, kInline);
  assert_int_equal(load.errors.size(), 1);
  assert_int_equal(load.errors[0].line, 13);
  assert_int_equal(load.errors[0].column, 22);
  assert_string_equal(load.errors[0].message.c_str(), "defaults.sensor.range_m: must be > 0, got -2");
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(every_obstacle_key_is_read),
      cmocka_unit_test(without_obstacles_the_defaults_hold),
      cmocka_unit_test(sensor_merges_with_defaults),
      cmocka_unit_test(documented_example_has_the_obstacles),
      cmocka_unit_test(bad_shapes_are_reported_at_their_values),
      cmocka_unit_test(bad_polygons),
      cmocka_unit_test(bad_motion),
      cmocka_unit_test(speed_above_the_bound),
      cmocka_unit_test(agents_may_not_start_inside_or_near_an_obstacle),
      cmocka_unit_test(obstacle_radii_are_checked),
      cmocka_unit_test(bad_sensor_values),
      cmocka_unit_test(sensor_rules_with_obstacles),
      cmocka_unit_test(sensor_error_in_defaults_is_reported_once),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
