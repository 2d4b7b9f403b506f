// The scenario loader (docs/scenario-format.md): a complete file reads to exactly the values
// it holds (defaults merged, raster flipped), and every class of mistake gives an error that
// names the right file, line (and column) and says what is wrong. Line numbers are asserted
// exactly: an error at the wrong line is a wrong error.
//
// Most broken files are the minimal valid file kMinimal with one line replaced, so the line
// numbers of the table below stay true; files under data/ cover what needs a real file (the
// raster, its folder, a missing file).
#include <cmath>
#include <cstdio>
#include <cstring>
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
using dfcov::sim::AgentSpec;
using dfcov::sim::FaultKind;
using dfcov::sim::load_scenario_file;
using dfcov::sim::load_scenario_text;
using dfcov::sim::Scenario;
using dfcov::sim::ScenarioError;
using dfcov::sim::ScenarioLoad;
namespace ctrl = dfcov::ctrl;

const char* const kInline = "inline.toml";

// Line numbers, for the tests that replace one line:
//   1 name   2 [world]   3 origin_m   4 size_m   5 cell_m   6 [time]   7 duration_s
//   8 period_s   9 [task]   10 kind   11 [[agents]]   12 id   13 start   14 adf
const char* const kMinimal = R"(name = "minimal"
[world]
origin_m = [0.0, 0.0]
size_m = [10.0, 10.0]
cell_m = 0.5
[time]
duration_s = 9.0
period_s = 0.05
[task]
kind = "uniform"
[[agents]]
id = 1
start = [5.0, 5.0, 0.0]
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 2.0 }
)";

std::string data_path(const char* name) { return std::string(DFCOV_SCENARIO_TEST_DATA) + "/" + name; }

// `text` with its 1-based line `line` replaced by `by` (which may hold several lines).
std::string replace_line(const std::string& text, int line, const std::string& by) {
  std::size_t begin = 0;
  for (int i = 1; i < line; ++i) begin = text.find('\n', begin) + 1;
  const std::size_t end = text.find('\n', begin);
  return text.substr(0, begin) + by + text.substr(end);
}

ScenarioLoad load_text(const std::string& text) { return load_scenario_text(text, kInline); }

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

// Some error's message contains `needle`, and that error is at file:line:column exactly.
void check_error(const ScenarioLoad& load, const std::string& file, int line, int column,
                 const char* needle, const char* src_file, int src_line) {
  for (const ScenarioError& e : load.errors) {
    if (e.message.find(needle) == std::string::npos) continue;
    if (e.file == file && e.line == line && e.column == column && !load.scenario) return;
    print_message("error \"%s\" is at %s:%d:%d, expected %s:%d:%d%s\n", needle, e.file.c_str(),
                  e.line, e.column, file.c_str(), line, column,
                  load.scenario ? " (and a scenario was returned)" : "");
    print_errors(load);
    _fail(src_file, src_line);
    return;
  }
  print_message("no error contains \"%s\"; the errors are:\n", needle);
  print_errors(load);
  _fail(src_file, src_line);
}
#define assert_error(load, file, line, column, needle) \
  check_error((load), (file), (line), (column), (needle), __FILE__, __LINE__)

void check_error_count(const ScenarioLoad& load, std::size_t expected, const char* file, int line) {
  if (load.errors.size() == expected) return;
  print_message("expected %zu error(s), got %zu:\n", expected, load.errors.size());
  print_errors(load);
  _fail(file, line);
}
#define assert_error_count(load, n) check_error_count((load), (n), __FILE__, __LINE__)

void check_near(double actual, double expected, const char* text, const char* file, int line) {
  if (std::fabs(actual - expected) <= 1e-12 * (1.0 + std::fabs(expected))) return;
  print_message("%s = %.17g, expected %.17g\n", text, actual, expected);
  _fail(file, line);
}
#define assert_near(actual, expected) check_near((actual), (expected), #actual, __FILE__, __LINE__)

// ---------------------------------------------------------------------------------------
// Valid files

void test_complete_file_reads_every_value(void** /*state*/) {
  const std::string path = data_path("complete.toml");
  const ScenarioLoad load = load_scenario_file(path);
  assert_valid(load);
  const Scenario& s = *load.scenario;

  assert_string_equal(s.name.c_str(), "complete-raster_1");
  assert_string_equal(s.description.c_str(), "A 3 x 2 cell world with a raster density and three agents.");
  assert_string_equal(s.source_path.c_str(), path.c_str());

  assert_near(s.grid.origin_x_m, -1.5);
  assert_near(s.grid.origin_y_m, 2.0);
  assert_near(s.grid.cell_m, 1.0);
  assert_int_equal(s.grid.cols, 3);
  assert_int_equal(s.grid.rows, 2);

  assert_near(s.duration_s, 12.0);
  assert_near(s.period_s, 0.1);
  assert_int_equal(s.log_every_steps, 3);

  assert_int_equal(s.mission.task.kind, ctrl::TaskKind::static_density);
  assert_int_equal(s.mission.task.density_source, ctrl::DensitySource::raster);
  // The CSV's first line is the top row; the raster's row 0 is the bottom one.
  const std::vector<float> raster = {4.5f, 5.0f, 6.0f, 1.0f, 2.0f, 3.0f};
  assert_int_equal(s.density_raster.size(), raster.size());
  for (std::size_t i = 0; i < raster.size(); ++i) {
    assert_near(static_cast<double>(s.density_raster[i]), static_cast<double>(raster[i]));
  }

  assert_int_equal(s.mission.cost.error_kind, ctrl::ErrorKind::relative);
  assert_near(s.mission.cost.relative_offset, 0.5);
  assert_int_equal(s.mission.cost.penalty_exponent, 4);

  assert_int_equal(s.agents.size(), 3);
  for (const AgentSpec& a : s.agents) {
    assert_near(a.config.period_s, 0.1);
    assert_near(a.config.radii.safety_m, 0.3);
    assert_near(a.config.radii.detection_m, 1.5);
  }

  // Agent 7 sets only id and start: everything else comes from [defaults].
  const AgentSpec& a = s.agents[0];
  assert_int_equal(a.config.id, 7);
  assert_near(a.start.x_m, -1.0);
  assert_near(a.start.y_m, 2.5);
  assert_near(a.start.theta_rad, 0.25);
  assert_int_equal(a.config.dynamics, ctrl::DynamicsKind::unicycle);
  assert_int_equal(a.config.steering, ctrl::Steering::look_ahead);
  assert_near(a.config.look_ahead_m, 0.4);
  assert_near(a.config.limits.max_speed_mps, 0.8);
  assert_near(a.config.limits.max_turn_radps, 2.0);
  assert_near(a.config.gains.coverage, 2.0);
  assert_near(a.config.gains.collision, 3.0);
  assert_near(a.config.guard_share, 0.4);
  assert_int_equal(a.config.adf.kind, ctrl::AdfKind::gaussian);
  assert_near(a.config.adf.amplitude, 3.0);
  assert_near(a.config.adf.sigma_x_m, 0.7);
  assert_near(a.config.adf.sigma_y_m, 0.7);
  assert_near(a.config.adf.window_sigmas, 4.0);

  // Agent 8 overrides some keys; inline tables merge key by key over [defaults].
  const AgentSpec& b = s.agents[1];
  assert_int_equal(b.config.id, 8);
  assert_near(b.start.x_m, 0.0);
  assert_near(b.start.y_m, 3.0);
  assert_near(b.start.theta_rad, -1.0);
  assert_int_equal(b.config.dynamics, ctrl::DynamicsKind::single_integrator);
  assert_int_equal(b.config.steering, ctrl::Steering::direct);
  assert_near(b.config.look_ahead_m, 0.4);
  assert_near(b.config.limits.max_speed_mps, 0.5);
  assert_near(b.config.limits.max_turn_radps, 2.0);  // defaults.limits.max_turn_radps survives
  assert_near(b.config.gains.coverage, 2.0);
  assert_near(b.config.gains.collision, 0.0);
  assert_near(b.config.guard_share, 0.4);
  assert_int_equal(b.config.adf.kind, ctrl::AdfKind::gaussian);  // kind and amplitude inherited
  assert_near(b.config.adf.amplitude, 3.0);
  assert_near(b.config.adf.sigma_x_m, 0.6);  // its sigma_x_m/sigma_y_m replace defaults' sigma_m
  assert_near(b.config.adf.sigma_y_m, 0.4);
  assert_near(b.config.adf.window_sigmas, 3.0);

  // Agent 65535 names another ADF kind: defaults.adf does not merge into it.
  const AgentSpec& c = s.agents[2];
  assert_int_equal(c.config.id, 65535);
  assert_near(c.start.x_m, 1.25);
  assert_near(c.start.y_m, 3.75);
  assert_near(c.start.theta_rad, 0.0);
  assert_int_equal(c.config.dynamics, ctrl::DynamicsKind::unicycle);
  assert_int_equal(c.config.steering, ctrl::Steering::look_ahead);
  assert_near(c.config.look_ahead_m, 0.9);
  assert_near(c.config.limits.max_speed_mps, 0.8);
  assert_near(c.config.limits.max_turn_radps, 2.0);
  assert_near(c.config.gains.coverage, 2.0);
  assert_near(c.config.gains.collision, 3.0);
  assert_near(c.config.guard_share, 0.3);
  assert_int_equal(c.config.adf.kind, ctrl::AdfKind::field_of_view);
  assert_near(c.config.adf.amplitude, 2.0);
  assert_near(c.config.adf.sigma_x_m, 0.9);
  assert_near(c.config.adf.fov_slope_per_m, 3.0);
  assert_near(c.config.adf.fov_angle_rad, 120.0 * kPi / 180.0);
  assert_near(c.config.adf.window_sigmas, 5.0);

  assert_int_equal(s.faults.size(), 1);
  assert_int_equal(s.faults[0].kind, FaultKind::agent_stops);
  assert_int_equal(s.faults[0].agent_id, 8);
  assert_near(s.faults[0].at_s, 6.0);

  assert_int_equal(s.task_map_times_s.size(), 3);
  assert_near(s.task_map_times_s[0], 0.0);
  assert_near(s.task_map_times_s[1], 6.0);
  assert_near(s.task_map_times_s[2], 12.0);
}

void test_minimal_file_gets_the_defaults(void** /*state*/) {
  const ScenarioLoad load = load_text(kMinimal);
  assert_valid(load);
  const Scenario& s = *load.scenario;
  assert_string_equal(s.name.c_str(), "minimal");
  assert_string_equal(s.description.c_str(), "");
  assert_string_equal(s.source_path.c_str(), kInline);
  assert_int_equal(s.grid.cols, 20);
  assert_int_equal(s.grid.rows, 20);
  assert_int_equal(s.log_every_steps, 1);
  assert_int_equal(s.mission.task.kind, ctrl::TaskKind::uniform);
  assert_near(s.mission.task.uniform_level, 1.0);
  assert_true(s.density_raster.empty());
  assert_int_equal(s.mission.cost.error_kind, ctrl::ErrorKind::absolute);
  assert_near(s.mission.cost.relative_offset, 1.0);
  assert_int_equal(s.mission.cost.penalty_exponent, 2);
  assert_true(s.faults.empty());
  // Task maps at the start, a third, two thirds and the end.
  assert_int_equal(s.task_map_times_s.size(), 4);
  assert_near(s.task_map_times_s[0], 0.0);
  assert_near(s.task_map_times_s[1], 3.0);
  assert_near(s.task_map_times_s[2], 6.0);
  assert_near(s.task_map_times_s[3], 9.0);

  assert_int_equal(s.agents.size(), 1);
  const ctrl::AgentConfig& c = s.agents[0].config;
  assert_int_equal(c.dynamics, ctrl::DynamicsKind::single_integrator);
  assert_int_equal(c.steering, ctrl::Steering::automatic);
  assert_near(c.look_ahead_m, 0.5);
  assert_near(c.limits.max_speed_mps, 1.0);
  assert_near(c.limits.max_turn_radps, 1.0);
  assert_near(c.gains.coverage, 1.0);
  assert_near(c.gains.collision, 1.0);
  assert_near(c.guard_share, 0.45);
  assert_near(c.radii.safety_m, 0.5);
  assert_near(c.radii.detection_m, 1.0);
  assert_near(c.period_s, 0.05);
  assert_near(c.adf.window_sigmas, 4.0);
  assert_near(c.gains.waypoint, 1.0);
  const ctrl::SwitchingParams switching;
  assert_near(c.switching.stall_gradient, switching.stall_gradient);
  assert_near(c.switching.recover_gradient, switching.recover_gradient);
  assert_near(c.switching.reach_m, switching.reach_m);
  assert_near(c.switching.uncovered_share, switching.uncovered_share);
  assert_near(c.switching.claim_exclusion_m, switching.claim_exclusion_m);
  assert_near(c.switching.claim_timeout_s, switching.claim_timeout_s);
  assert_near(c.switching.idle_recheck_s, switching.idle_recheck_s);

  // No [comms]: unlimited range (0), no delay, no loss, seed 1, one tile a tick.
  assert_near(s.comms.range_m, 0.0);
  assert_near(s.comms.delay_s, 0.0);
  assert_near(s.comms.loss_probability, 0.0);
  assert_int_equal(s.comms.seed, 1);
  assert_int_equal(s.comms.tiles_per_tick, 1);
}

void test_sinusoid_density(void** /*state*/) {
  // (1.35) of the thesis when the sinusoid table is left out.
  ScenarioLoad load = load_text(replace_line(kMinimal, 10, "kind = \"static\"\ndensity = \"sinusoid\""));
  assert_valid(load);
  const ctrl::TaskSpec& t = load.scenario->mission.task;
  assert_int_equal(t.kind, ctrl::TaskKind::static_density);
  assert_int_equal(t.density_source, ctrl::DensitySource::sinusoid);
  assert_near(t.sinusoid.amplitude, 0.5);
  assert_near(t.sinusoid.wavenumber_per_m, 0.3);
  assert_near(t.sinusoid.offset, 1.0);

  load = load_text(replace_line(
      kMinimal, 10,
      "kind = \"static\"\ndensity = \"sinusoid\"\n"
      "sinusoid = { amplitude = 0.25, wavenumber_per_m = 0.1, offset = 2.0 }"));
  assert_valid(load);
  const ctrl::TaskSpec& u = load.scenario->mission.task;
  assert_near(u.sinusoid.amplitude, 0.25);
  assert_near(u.sinusoid.wavenumber_per_m, 0.1);
  assert_near(u.sinusoid.offset, 2.0);
}

void test_targets_and_adf_kinds(void** /*state*/) {
  const char* text = R"(name = "targets"
[world]
origin_m = [0.0, 0.0]
size_m = [10.0, 10.0]
cell_m = 0.5
[time]
duration_s = 9.0
period_s = 0.05
[task]
kind = "targets"
[[task.targets]]
position_m = [2.0, 3.0]
adf = { kind = "polynomial", amplitude = 4.0, radius_m = 1.5 }
[[task.targets]]
position_m = [8.0, 7.5]
adf = { kind = "gaussian", amplitude = 5.0, sigma_x_m = 2.0, sigma_y_m = 1.0, window_sigmas = 2.5 }
[[agents]]
id = 1
start = [5.0, 5.0, 0.0]
adf = { kind = "field_of_view", amplitude = 1.5, sigma_m = 2.0, angle_rad = 1.0 }
)";
  const ScenarioLoad load = load_text(text);
  assert_valid(load);
  const ctrl::TaskSpec& t = load.scenario->mission.task;
  assert_int_equal(t.kind, ctrl::TaskKind::target_assignment);
  assert_int_equal(t.targets.size(), 2);
  assert_near(t.targets[0].x_m, 2.0);
  assert_near(t.targets[0].y_m, 3.0);
  assert_int_equal(t.targets[0].descriptor.kind, ctrl::AdfKind::polynomial);
  assert_near(t.targets[0].descriptor.amplitude, 4.0);
  assert_near(t.targets[0].descriptor.radius_m, 1.5);
  assert_near(t.targets[1].x_m, 8.0);
  assert_near(t.targets[1].y_m, 7.5);
  assert_int_equal(t.targets[1].descriptor.kind, ctrl::AdfKind::gaussian);
  assert_near(t.targets[1].descriptor.amplitude, 5.0);
  assert_near(t.targets[1].descriptor.sigma_x_m, 2.0);
  assert_near(t.targets[1].descriptor.sigma_y_m, 1.0);
  assert_near(t.targets[1].descriptor.window_sigmas, 2.5);

  const ctrl::AdfParams& fov = load.scenario->agents[0].config.adf;
  assert_int_equal(fov.kind, ctrl::AdfKind::field_of_view);
  assert_near(fov.amplitude, 1.5);
  assert_near(fov.sigma_x_m, 2.0);
  assert_near(fov.fov_angle_rad, 1.0);
  assert_near(fov.fov_slope_per_m, 2.0);  // defaults: k = 2 /m, window 4 σ
  assert_near(fov.window_sigmas, 4.0);
}

void test_coverage_tasks(void** /*state*/) {
  // Effective coverage: C* defaults to 1 and δ stays 0.
  ScenarioLoad load = load_text(replace_line(kMinimal, 10, "kind = \"effective\""));
  assert_valid(load);
  const ctrl::TaskSpec& e = load.scenario->mission.task;
  assert_int_equal(e.kind, ctrl::TaskKind::effective);
  assert_near(e.required_coverage, 1.0);
  assert_near(e.decay_rate_per_s, 0.0);

  load = load_text(replace_line(kMinimal, 10, "kind = \"effective\"\nrequired_coverage = 2.5"));
  assert_valid(load);
  assert_near(load.scenario->mission.task.required_coverage, 2.5);

  // Persistent coverage carries its δ; an integer is a number like any other.
  load = load_text(replace_line(kMinimal, 10, "kind = \"persistent\"\ndecay_rate_per_s = -0.01"));
  assert_valid(load);
  const ctrl::TaskSpec& p = load.scenario->mission.task;
  assert_int_equal(p.kind, ctrl::TaskKind::persistent);
  assert_near(p.required_coverage, 1.0);
  assert_near(p.decay_rate_per_s, -0.01);

  load = load_text(
      replace_line(kMinimal, 10, "kind = \"persistent\"\nrequired_coverage = 3\ndecay_rate_per_s = -1"));
  assert_valid(load);
  assert_near(load.scenario->mission.task.required_coverage, 3.0);
  assert_near(load.scenario->mission.task.decay_rate_per_s, -1.0);
}

void test_documented_example_is_valid(void** /*state*/) {
  std::ifstream doc(DFCOV_SCENARIO_FORMAT_DOC);
  assert_true(doc.good());
  std::stringstream all;
  all << doc.rdbuf();
  const std::string text = all.str();
  // The first ```toml block is the complete example.
  const std::string fence = "```toml\n";
  const std::size_t begin = text.find(fence);
  assert_true(begin != std::string::npos);
  const std::size_t end = text.find("```", begin + fence.size());
  assert_true(end != std::string::npos);
  const ScenarioLoad load =
      load_scenario_text(text.substr(begin + fence.size(), end - begin - fence.size()), "example.toml");
  assert_valid(load);
  const Scenario& s = *load.scenario;
  assert_string_equal(s.name.c_str(), "targets-mixed-team");
  assert_int_equal(s.grid.cols, 80);
  assert_int_equal(s.mission.task.targets.size(), 2);
  assert_int_equal(s.agents.size(), 5);
  assert_near(s.agents[1].config.limits.max_speed_mps, 0.5);  // the comments of the example hold
  assert_near(s.agents[1].config.limits.max_turn_radps, 1.5);
  assert_near(s.agents[3].config.adf.amplitude, 3.0);
  assert_near(s.agents[3].config.adf.sigma_x_m, 4.0);
  assert_near(s.agents[3].config.adf.sigma_y_m, 2.0);
  assert_int_equal(s.faults.size(), 1);
  assert_near(s.comms.range_m, 30.0);
  assert_near(s.agents[0].config.gains.waypoint, 1.0);
  // The robot with drift: its limits merge over [defaults], its true base is not its model.
  assert_near(s.agents[4].config.limits.max_turn_radps, 1.5);
  assert_near(s.agents[4].start_velocity.linear_mps.x(), 0.3);
  assert_near(s.agents[4].plant.mass_kg, 11.0);
  assert_near(s.agents[4].config.body.mass_kg, 10.0);
}

void test_world_of_whole_cells_within_rounding(void** /*state*/) {
  // 40 / 0.1 is 399.99999999999994 in binary: still 400 cells.
  const ScenarioLoad load =
      load_text(replace_line(replace_line(kMinimal, 4, "size_m = [40.0, 10.0]"), 5, "cell_m = 0.1"));
  assert_valid(load);
  assert_int_equal(load.scenario->grid.cols, 400);
  assert_int_equal(load.scenario->grid.rows, 100);
}

// ---------------------------------------------------------------------------------------
// Broken files: one class of mistake each

void test_syntax_error(void** /*state*/) {
  // The array is not closed; the parser finds out at the next line.
  ScenarioLoad load = load_text(replace_line(kMinimal, 4, "size_m = [10.0, 10.0"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 5, 1, "TOML syntax error");

  // A key given twice.
  load = load_text(replace_line(kMinimal, 12, "id = 1\nid = 2"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 13, 6, "TOML syntax error");
  assert_error(load, kInline, 13, 6, "'id'");
}

void test_wrong_types(void** /*state*/) {
  ScenarioLoad load = load_text(replace_line(kMinimal, 5, "cell_m = \"0.5\""));
  assert_error_count(load, 1);
  assert_error(load, kInline, 5, 10, "world.cell_m: expected a number, got a string");

  load = load_text(replace_line(kMinimal, 12, "id = 1.5"));
  assert_error(load, kInline, 12, 6, "agents[0].id: expected an integer, got a floating-point number");

  load = load_text(replace_line(kMinimal, 13, "start = [5.0, 5.0]"));
  assert_error(load, kInline, 13, 9, "agents[0].start: expected 3 numbers, got 2");

  load = load_text(replace_line(kMinimal, 10, "kind = \"uniformly\""));
  assert_error(load, kInline, 10, 8,
               "task.kind: must be one of \"uniform\", \"static\", \"targets\", \"effective\", "
               "\"persistent\", got \"uniformly\"");

  load = load_text(replace_line(kMinimal, 14, "adf = 3"));
  assert_error(load, kInline, 14, 7, "agents[0].adf: expected a table, got an integer");
}

void test_missing_required_keys(void** /*state*/) {
  // A missing key points at the table that should hold it.
  ScenarioLoad load = load_text(replace_line(kMinimal, 5, ""));
  assert_error_count(load, 1);
  assert_error(load, kInline, 2, 1, "missing required key 'cell_m' in world");

  load = load_text(replace_line(kMinimal, 13, ""));
  assert_error_count(load, 1);
  assert_error(load, kInline, 11, 1, "missing required key 'start' in agents[0]");

  load = load_text(replace_line(kMinimal, 14, "adf = { kind = \"gaussian\", sigma_m = 2.0 }"));
  assert_error(load, kInline, 14, 7, "missing required key 'amplitude' in agents[0].adf");

  load = load_text(replace_line(kMinimal, 14, ""));
  assert_error(load, kInline, 11, 1, "missing required key 'adf' in agents[0]");

  // A missing top-level table has no line of its own.
  load = load_text(replace_line(replace_line(replace_line(kMinimal, 6, ""), 7, ""), 8, ""));
  assert_error_count(load, 1);
  assert_error(load, kInline, 0, 0, "missing required table [time]");

  load = load_text(replace_line(kMinimal, 1, ""));
  assert_error(load, kInline, 0, 0, "missing required key 'name' at the top level");
}

void test_unknown_keys(void** /*state*/) {
  const char* text = R"(name = "unknown-keys"
descripton = "typo at the top level"
[world]
origin_m = [0.0, 0.0]
size_m = [10.0, 10.0]
cell_m = 0.5
[time]
duration_s = 9.0
period_s = 0.05
[task]
kind = "static"
density = "sinusoid"
level = 2.0
[defaults]
adf = { kind = "gaussian", amplitude = 1.0, sigma_m = 1.0 }
id = 3
[[agents]]
id = 1
start = [1.0, 1.0, 0.0]
[[agents]]
id = 2
start = [3.0, 1.0, 0.0]
[[agents]]
id = 3
start = [5.0, 1.0, 0.0]
limits = { max_sped_mps = 1.0 }
adf = { kind = "polynomial", amplitude = 1.0, radius_m = 1.0, sigma_m = 1.0 }
)";
  const ScenarioLoad load = load_text(text);
  assert_error_count(load, 5);
  assert_error(load, kInline, 2, 1, "unknown key 'descripton' at the top level (did you mean 'description'?)");
  assert_error(load, kInline, 13, 1, "unknown key 'level' in task: not used when kind = \"static\"");
  assert_error(load, kInline, 16, 1, "unknown key 'id' in defaults: id and start are given in each [[agents]]");
  assert_error(load, kInline, 26, 12,
               "unknown key 'max_sped_mps' in agents[2].limits (did you mean 'max_speed_mps'?)");
  assert_error(load, kInline, 27, 63, "unknown key 'sigma_m' in agents[2].adf: not a key of kind = \"polynomial\"");
}

void test_nan_and_inf_are_rejected(void** /*state*/) {
  ScenarioLoad load = load_text(replace_line(kMinimal, 5, "cell_m = nan"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 5, 10, "world.cell_m: must be a finite number, got nan");

  load = load_text(replace_line(kMinimal, 13, "start = [5.0, -inf, 0.0]"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 13, 15, "agents[0].start[1]: must be a finite number, got -inf");
}

void test_out_of_range_values(void** /*state*/) {
  ScenarioLoad load = load_text(
      replace_line(kMinimal, 14, "adf = { kind = \"gaussian\", amplitude = 3.0, sigma_m = -1.0 }"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 14, 55, "agents[0].adf.sigma_m: must be in [1e-06, 10000], got -1");

  // The upper ends of the controller's ranges (kAdfRealFields) are named too.
  load = load_text(replace_line(kMinimal, 14, "adf = { kind = \"gaussian\", amplitude = 2e6, sigma_m = 1.0 }"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 14, 40, "agents[0].adf.amplitude: must be in (0, 1000000], got 2000000");

  load = load_text(replace_line(
      kMinimal, 14, "adf = { kind = \"gaussian\", amplitude = 3.0, sigma_m = 1.0, window_sigmas = 20 }"));
  assert_error(load, kInline, 14, 76, "agents[0].adf.window_sigmas: must be in [1, 10], got 20");

  load = load_text(replace_line(
      kMinimal, 14,
      "adf = { kind = \"field_of_view\", amplitude = 3.0, sigma_m = 1.0, angle_deg = 400.0 }"));
  assert_error(load, kInline, 14, 77, "agents[0].adf.angle_deg: must be in (0, 360] degrees, got 400");

  load = load_text(replace_line(kMinimal, 8, "period_s = 0.05\nlog_every_steps = 0"));
  assert_error(load, kInline, 9, 19, "time.log_every_steps: must be an integer ≥ 1, got 0");

  load = load_text(replace_line(kMinimal, 12, "id = 70000"));
  assert_error(load, kInline, 12, 6, "agents[0].id: must be an integer in 0..65535, got 70000");

  load = load_text(replace_line(kMinimal, 10, "kind = \"uniform\"\nlevel = -2.0"));
  assert_error(load, kInline, 11, 9, "task.level: must be > 0, got -2");

  load = load_text(replace_line(kMinimal, 10, "kind = \"static\"\ndensity = \"sinusoid\"\nsinusoid = { amplitude = 0.6 }"));
  assert_error(load, kInline, 12, 12, "task.sinusoid: the density offset + amplitude");

  // A controller rule on a value nobody wrote names the key to add and says it is the default.
  load = load_text(replace_line(kMinimal, 8, "period_s = 0.05\n[cost]\nerror = \"relative\"\npenalty_exponent = 9"));
  assert_error(load, kInline, 11, 20, "cost.penalty_exponent: must be an integer in 2..8, got 9");

  load = load_text(replace_line(kMinimal, 8, "period_s = 0.05\n[collision]\nsafety_m = 1.0\ndetection_m = 0.8"));
  assert_error(load, kInline, 11, 15, "collision.detection_m: must be greater than safety_m (1 m), got 0.8");
}

void test_coverage_task_errors(void** /*state*/) {
  // δ is required for persistent coverage: the error points at [task].
  ScenarioLoad load = load_text(replace_line(kMinimal, 10, "kind = \"persistent\""));
  assert_error_count(load, 1);
  assert_error(load, kInline, 9, 1, "missing required key 'decay_rate_per_s' in task");

  // With a bad C* as well, both are reported.
  load = load_text(replace_line(kMinimal, 10, "kind = \"persistent\"\nrequired_coverage = 0"));
  assert_error_count(load, 2);
  assert_error(load, kInline, 9, 1, "missing required key 'decay_rate_per_s' in task");
  assert_error(load, kInline, 11, 21, "task.required_coverage: must be > 0, got 0");

  // δ must be < 0: positive and zero are both errors naming the key at its value.
  load = load_text(replace_line(kMinimal, 10, "kind = \"persistent\"\ndecay_rate_per_s = 0.5"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 11, 20, "task.decay_rate_per_s: must be < 0 (coverage decays), got 0.5");

  load = load_text(replace_line(kMinimal, 10, "kind = \"persistent\"\ndecay_rate_per_s = 0.0"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 11, 20, "task.decay_rate_per_s: must be < 0 (coverage decays), got 0");

  load = load_text(replace_line(kMinimal, 10, "kind = \"persistent\"\ndecay_rate_per_s = \"-0.1\""));
  assert_error_count(load, 1);
  assert_error(load, kInline, 11, 20, "task.decay_rate_per_s: expected a number, got a string");

  // Both wrong: each key is named on its own line.
  load = load_text(replace_line(
      kMinimal, 10, "kind = \"persistent\"\nrequired_coverage = -1\ndecay_rate_per_s = 1"));
  assert_error_count(load, 2);
  assert_error(load, kInline, 11, 21, "task.required_coverage: must be > 0, got -1");
  assert_error(load, kInline, 12, 20, "task.decay_rate_per_s: must be < 0 (coverage decays), got 1");

  // Effective coverage has no δ.
  load = load_text(replace_line(kMinimal, 10, "kind = \"effective\"\ndecay_rate_per_s = -0.01"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 11, 1,
               "unknown key 'decay_rate_per_s' in task: not used when kind = \"effective\"");

  // C* must be > 0 and finite, for either kind.
  load = load_text(replace_line(kMinimal, 10, "kind = \"effective\"\nrequired_coverage = 0.0"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 11, 21, "task.required_coverage: must be > 0, got 0");

  load = load_text(replace_line(kMinimal, 10, "kind = \"effective\"\nrequired_coverage = -2"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 11, 21, "task.required_coverage: must be > 0, got -2");

  load = load_text(replace_line(kMinimal, 10, "kind = \"effective\"\nrequired_coverage = nan"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 11, 21, "task.required_coverage: must be a finite number, got nan");

  load = load_text(
      replace_line(kMinimal, 10, "kind = \"persistent\"\nrequired_coverage = inf\ndecay_rate_per_s = -0.1"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 11, 21, "task.required_coverage: must be a finite number, got inf");

  load = load_text(replace_line(kMinimal, 10, "kind = \"persistent\"\ndecay_rate_per_s = -nan"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 11, 20, "task.decay_rate_per_s: must be a finite number");

  // The keys of one kind are errors in the others.
  load = load_text(replace_line(kMinimal, 10, "kind = \"effective\"\nlevel = 2.0"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 11, 1, "unknown key 'level' in task: not used when kind = \"effective\"");

  load = load_text(replace_line(kMinimal, 10, "kind = \"persistent\"\ndecay_rate_per_s = -0.1\nlevel = 2.0"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 12, 1, "unknown key 'level' in task: not used when kind = \"persistent\"");

  load = load_text(replace_line(kMinimal, 10, "kind = \"uniform\"\nrequired_coverage = 1.0"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 11, 1,
               "unknown key 'required_coverage' in task: not used when kind = \"uniform\"");

  load = load_text(replace_line(kMinimal, 10, "kind = \"static\"\ndensity = \"sinusoid\"\ndecay_rate_per_s = -1"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 12, 1, "unknown key 'decay_rate_per_s' in task: not used when kind = \"static\"");
}

void test_world_size_must_be_whole_cells_and_fit(void** /*state*/) {
  ScenarioLoad load = load_text(replace_line(kMinimal, 4, "size_m = [10.25, 10.0]"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 4, 10,
               "world.size_m: width 10.25 m is not a whole number of cells of 0.5 m (20.5 cells)");

  load = load_text(replace_line(kMinimal, 4, "size_m = [1000.0, 1000.0]"));
  assert_error(load, kInline, 2, 1, "2000 × 2000 = 4000000 cells exceed the controller's map capacity");
}

void test_duplicate_agent_id_points_at_the_second(void** /*state*/) {
  const std::string text = std::string(kMinimal) +
                           "[[agents]]\n"                                    // 15
                           "id = 1\n"                                        // 16
                           "start = [7.0, 5.0, 0.0]\n"                       // 17
                           "adf = { kind = \"polynomial\", amplitude = 1.0, radius_m = 1.0 }\n";
  const ScenarioLoad load = load_text(text);
  assert_error_count(load, 1);
  assert_error(load, kInline, 16, 6, "agents[1].id: duplicate id 1 (agents[0] at line 12 has it already)");
}

void test_start_outside_the_world(void** /*state*/) {
  // The world is [0, 10) × [0, 10): its upper edges belong to no cell.
  const ScenarioLoad load = load_text(replace_line(kMinimal, 13, "start = [10.0, 5.0, 0.0]"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 13, 9,
               "agents[0].start: (10, 5) is outside the world: x must be in [0, 10) and y in [0, 10)");
}

void test_fault_naming_an_unknown_agent(void** /*state*/) {
  const std::string text = std::string(kMinimal) +
                           "[[faults]]\n"            // 15
                           "kind = \"agent_stops\"\n"  // 16
                           "agent = 2\n"             // 17
                           "at_s = 10.0\n";          // 18
  const ScenarioLoad load = load_text(text);
  assert_error_count(load, 2);
  assert_error(load, kInline, 17, 9, "faults[0].agent: no agent has id 2");
  assert_error(load, kInline, 18, 8, "faults[0].at_s: must be within [0, 9] s (time.duration_s), got 10");
}

void test_speed_rule_explains_the_largest_speed(void** /*state*/) {
  // The limit is the controller's (guard_share·(R − r) less its margin, over the period);
  // the message must quote exactly that number, and that number must be accepted.
  ctrl::AgentConfig defaults;
  const double largest_mps = ctrl::max_safe_speed_mps(defaults);
  char largest[64];
  std::snprintf(largest, sizeof largest, "%.10g", largest_mps);
  assert_true(largest_mps > 4.0 && largest_mps < 4.5);  // 0.45·(1 − 0.5)/0.05 = 4.5 without margin

  ScenarioLoad load = load_text(replace_line(kMinimal, 13, "start = [5.0, 5.0, 0.0]\nlimits = { max_speed_mps = 5.0 }"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 14, 28, "agents[0].limits.max_speed_mps: 5 m/s is too fast for the collision guard");
  assert_error(load, kInline, 14, 28, "max_speed_mps·period_s = 5 · 0.05 = 0.25 m must not exceed");
  const std::string expected = std::string("the largest allowed speed is ") + largest + " m/s";
  assert_error(load, kInline, 14, 28, expected.c_str());

  // The quoted speed itself passes; a little more does not: the loader adds no rule of its own.
  load = load_text(replace_line(kMinimal, 13, std::string("start = [5.0, 5.0, 0.0]\nlimits = { max_speed_mps = ") + largest + " }"));
  assert_valid(load);
  std::snprintf(largest, sizeof largest, "%.10g", 1.001 * largest_mps);
  load = load_text(replace_line(kMinimal, 13, std::string("start = [5.0, 5.0, 0.0]\nlimits = { max_speed_mps = ") + largest + " }"));
  assert_error(load, kInline, 14, 28, "is too fast for the collision guard");

  // The same rule broken through [defaults] is reported once, at the default.
  const std::string text = replace_line(kMinimal, 10,
                                        "kind = \"uniform\"\n"
                                        "[defaults]\n"                           // 11
                                        "limits = { max_speed_mps = 6.0 }") +    // 12
                           "[[agents]]\n"                                        // 17
                           "id = 2\n"
                           "start = [7.0, 5.0, 0.0]\n"
                           "adf = { kind = \"polynomial\", amplitude = 1.0, radius_m = 1.0 }\n";
  load = load_text(text);
  assert_error_count(load, 1);
  assert_error(load, kInline, 12, 28, "defaults.limits.max_speed_mps: 6 m/s is too fast");
}

void test_error_inherited_from_defaults_is_reported_once(void** /*state*/) {
  const std::string text = replace_line(kMinimal, 14, "") +
                           "[defaults]\n"                                                  // 15
                           "adf = { kind = \"gaussian\", amplitude = 1.0, sigma_m = -2.0 }\n"  // 16
                           "[[agents]]\n"
                           "id = 2\n"
                           "start = [7.0, 5.0, 0.0]\n";
  const ScenarioLoad load = load_text(text);
  assert_error_count(load, 1);
  assert_error(load, kInline, 16, 55, "defaults.adf.sigma_m: must be in [1e-06, 10000], got -2");
}

void test_several_errors_in_file_order(void** /*state*/) {
  const std::string path = data_path("several_errors.toml");
  const ScenarioLoad load = load_scenario_file(path);
  struct Expected {
    int line;
    const char* message;
  };
  const Expected expected[] = {
      {8, "agents[0].adf.sigma_m: must be in [1e-06, 10000], got 0"},
      {11, "agents[1].id: duplicate id 1 (agents[0] at line 6 has it already)"},
      {14, "unknown key 'max_turn' in agents[1].limits (did you mean 'max_turn_radps'?)"},
      {23, "time.period_s: must be > 0, got -0.05"},
      {27, "task.level: must be > 0, got 0"},
  };
  assert_error_count(load, sizeof expected / sizeof expected[0]);
  for (std::size_t i = 0; i < load.errors.size(); ++i) {
    const ScenarioError& e = load.errors[i];
    if (e.file != path || e.line != expected[i].line || e.message != expected[i].message) {
      print_message("error %zu is \"%s\", expected line %d \"%s\"\n", i, e.to_string().c_str(),
                    expected[i].line, expected[i].message);
      print_errors(load);
      fail();
    }
  }
  assert_false(load.scenario.has_value());
}

void test_missing_file(void** /*state*/) {
  const std::string path = data_path("no_such_scenario.toml");
  const ScenarioLoad load = load_scenario_file(path);
  assert_false(load.scenario.has_value());
  assert_error_count(load, 1);
  assert_error(load, path, 0, 0, "cannot read the scenario file: No such file or directory");
}

void test_raster_errors_name_the_csv_line(void** /*state*/) {
  const ScenarioLoad load = load_scenario_file(data_path("bad_raster.toml"));
  const std::string csv = data_path("bad_raster.csv");
  assert_error_count(load, 5);
  assert_error(load, csv, 2, 6, "'x' is not a number");
  assert_error(load, csv, 4, 6, "value -5.0 must be ≥ 0");
  assert_error(load, csv, 4, 12, "value nan is not finite");
  assert_error(load, csv, 4, 0, "expected 3 values (the grid's columns), got 4");
  assert_error(load, csv, 0, 0, "has 2 rows of values, the grid needs 3");
}

void test_raster_file_missing(void** /*state*/) {
  const std::string scenario = data_path("raster_elsewhere.toml");
  const std::string text =
      replace_line(kMinimal, 10, "kind = \"static\"\ndensity = \"raster\"\nraster = \"missing.csv\"");
  const ScenarioLoad load = load_scenario_text(text, scenario);
  assert_error_count(load, 1);
  // Relative to the scenario's folder, and reported at the key to fix.
  const std::string message =
      "task.raster: cannot read the raster file '" + data_path("missing.csv") + "': No such file or directory";
  assert_error(load, scenario, 12, 10, message.c_str());
}

void test_loader_never_throws(void** /*state*/) {
  std::string garbage;
  for (int i = 0; i < 512; ++i) garbage += static_cast<char>((i * 37 + 11) % 256);
  std::string deep = "a = ";
  for (int i = 0; i < 2000; ++i) deep += '[';
  const std::string texts[] = {"", "\n\n", garbage, deep, std::string("name = \"a\0b\"", 12),
                               "[[agents]]\n[agents]\n", "agents = 5\nfaults = 3\n"};
  for (const std::string& text : texts) {
    const ScenarioLoad load = load_text(text);
    assert_false(load.scenario.has_value());
    assert_true(!load.errors.empty());
    for (const ScenarioError& e : load.errors) assert_string_equal(e.file.c_str(), kInline);
  }
}

void test_error_to_string(void** /*state*/) {
  ScenarioError e;
  e.file = "a.toml";
  e.line = 3;
  e.column = 7;
  e.message = "bad";
  assert_string_equal(e.to_string().c_str(), "a.toml:3:7: bad");
  e.column = 0;
  assert_string_equal(e.to_string().c_str(), "a.toml:3: bad");
  e.line = 0;
  e.column = 5;  // a column without a line means nothing
  assert_string_equal(e.to_string().c_str(), "a.toml: bad");
}

// ---------------------------------------------------------------------------------------
// [comms], gains.waypoint and switching

// kMinimal followed by `extra` (its first line is line 15).
std::string with_tail(const std::string& extra) { return std::string(kMinimal) + extra; }

void test_comms_table_reads_every_value(void** /*state*/) {
  ScenarioLoad load = load_text(with_tail("[comms]\n"
                                          "range_m = 30.0\n"
                                          "delay_s = 0.1\n"
                                          "loss_probability = 0.05\n"
                                          "seed = 7\n"
                                          "tiles_per_tick = 3\n"));
  assert_valid(load);
  assert_near(load.scenario->comms.range_m, 30.0);
  assert_near(load.scenario->comms.delay_s, 0.1);
  assert_near(load.scenario->comms.loss_probability, 0.05);
  assert_int_equal(load.scenario->comms.seed, 7);
  assert_int_equal(load.scenario->comms.tiles_per_tick, 3);

  // Partial: the others keep their defaults; integers are numbers; the boundaries are valid.
  load = load_text(with_tail("[comms]\nrange_m = 5\nloss_probability = 0\nseed = 0\ntiles_per_tick = 0\n"));
  assert_valid(load);
  assert_near(load.scenario->comms.range_m, 5.0);
  assert_near(load.scenario->comms.delay_s, 0.0);
  assert_near(load.scenario->comms.loss_probability, 0.0);
  assert_int_equal(load.scenario->comms.seed, 0);
  assert_int_equal(load.scenario->comms.tiles_per_tick, 0);

  // An empty [comms] is the same as none.
  load = load_text(with_tail("[comms]\n"));
  assert_valid(load);
  assert_near(load.scenario->comms.range_m, 0.0);
  assert_int_equal(load.scenario->comms.seed, 1);
  assert_int_equal(load.scenario->comms.tiles_per_tick, 1);
}

void test_comms_errors(void** /*state*/) {
  // Each out-of-range value is reported at its value, line 16.
  ScenarioLoad load = load_text(with_tail("[comms]\nrange_m = 0.0\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 16, 11, "comms.range_m: must be > 0 (omit it for an unlimited range), got 0");

  load = load_text(with_tail("[comms]\nrange_m = -5\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 16, 11, "comms.range_m: must be > 0");

  load = load_text(with_tail("[comms]\ndelay_s = -0.1\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 16, 11, "comms.delay_s: must be ≥ 0, got -0.1");

  load = load_text(with_tail("[comms]\nloss_probability = 1.0\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 16, 20, "comms.loss_probability: must be in [0, 1)");
  assert_error(load, kInline, 16, 20, "got 1");

  load = load_text(with_tail("[comms]\nloss_probability = -0.01\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 16, 20, "comms.loss_probability: must be in [0, 1)");

  load = load_text(with_tail("[comms]\nseed = -3\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 16, 8, "comms.seed: must be an integer ≥ 0, got -3");

  load = load_text(with_tail("[comms]\nseed = 1.0\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 16, 8, "comms.seed: expected an integer, got a floating-point number");

  load = load_text(with_tail("[comms]\ntiles_per_tick = 1.5\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 16, 18, "comms.tiles_per_tick: expected an integer, got a floating-point number");

  load = load_text(with_tail("[comms]\ntiles_per_tick = -1\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 16, 18, "comms.tiles_per_tick: must be an integer ≥ 0, got -1");

  load = load_text(with_tail("[comms]\ndelay_s = nan\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 16, 11, "comms.delay_s: must be a finite number");

  // Several at once, each at its own line; a typo is suggested.
  load = load_text(with_tail("[comms]\nrange_m = 0\ndelay_s = -1\nrang_m = 3.0\n"));
  assert_error_count(load, 3);
  assert_error(load, kInline, 16, 11, "comms.range_m: must be > 0");
  assert_error(load, kInline, 17, 11, "comms.delay_s: must be ≥ 0");
  assert_error(load, kInline, 18, 1, "unknown key 'rang_m' in comms (did you mean 'range_m'?)");

  // [comms] is a top-level table; written inside [[agents]] it is an unknown agent key.
  load = load_text(replace_line(kMinimal, 1, "name = \"minimal\"\ncomms = 3"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 2, 9, "comms: expected a table, got an integer");
  load = load_text(with_tail("comms = { range_m = 3.0 }\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 15, 1, "unknown key 'comms' in agents[0]");
}

void test_waypoint_gain_merges_with_defaults(void** /*state*/) {
  const std::string text = with_tail(
      "gains = { waypoint = 3.0 }\n"                                        // 15: agents[0]
      "[defaults]\n"                                                        // 16
      "gains = { coverage = 2.0, waypoint = 0.5 }\n"                        // 17
      "[[agents]]\n"                                                        // 18
      "id = 2\n"
      "start = [7.0, 5.0, 0.0]\n"
      "adf = { kind = \"polynomial\", amplitude = 1.0, radius_m = 1.0 }\n");
  ScenarioLoad load = load_text(text);
  assert_valid(load);
  const ctrl::Gains& a = load.scenario->agents[0].config.gains;
  assert_near(a.waypoint, 3.0);
  assert_near(a.coverage, 2.0);  // from defaults.gains, key by key
  assert_near(a.collision, 1.0);
  const ctrl::Gains& b = load.scenario->agents[1].config.gains;
  assert_near(b.waypoint, 0.5);
  assert_near(b.coverage, 2.0);

  // α must be ≥ 0; in [defaults] it is reported once, there.
  load = load_text(with_tail("gains = { waypoint = -1.0 }\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 15, 22, "agents[0].gains.waypoint: must be ≥ 0, got -1");

  load = load_text(replace_line(text, 17, "gains = { waypoint = -0.5 }"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 17, 22, "defaults.gains.waypoint: must be ≥ 0, got -0.5");

  load = load_text(with_tail("gains = { waypiont = 1.0 }\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 15, 11, "unknown key 'waypiont' in agents[0].gains (did you mean 'waypoint'?)");
}

void test_switching_merges_with_defaults(void** /*state*/) {
  const std::string text = replace_line(kMinimal, 10,
                                        "kind = \"effective\"\n"  // 10
                                        "[defaults]\n"            // 11
                                        "switching = { stall_gradient = 0.2, reach_m = 2.0, "
                                        "uncovered_share = 0.1, idle_recheck_s = 3 }") +  // 12
                           "switching = { reach_m = 0.5, claim_timeout_s = 8, claim_exclusion_m = 4.0 }\n"
                           "[[agents]]\n"
                           "id = 2\n"
                           "start = [7.0, 5.0, 0.0]\n"
                           "adf = { kind = \"polynomial\", amplitude = 1.0, radius_m = 1.0 }\n"
                           "switching = { recover_gradient = 1.0 }\n";
  const ScenarioLoad load = load_text(text);
  assert_valid(load);
  const ctrl::SwitchingParams defaults;
  const ctrl::SwitchingParams& a = load.scenario->agents[0].config.switching;
  assert_near(a.stall_gradient, 0.2);                        // defaults.switching
  assert_near(a.recover_gradient, defaults.recover_gradient);  // nobody sets it
  assert_near(a.reach_m, 0.5);                               // its own over the default's
  assert_near(a.uncovered_share, 0.1);
  assert_near(a.claim_exclusion_m, 4.0);
  assert_near(a.claim_timeout_s, 8.0);
  assert_near(a.idle_recheck_s, 3.0);
  const ctrl::SwitchingParams& b = load.scenario->agents[1].config.switching;
  assert_near(b.stall_gradient, 0.2);
  assert_near(b.recover_gradient, 1.0);
  assert_near(b.reach_m, 2.0);
  assert_near(b.uncovered_share, 0.1);
  assert_near(b.claim_exclusion_m, defaults.claim_exclusion_m);
  assert_near(b.claim_timeout_s, defaults.claim_timeout_s);
  assert_near(b.idle_recheck_s, 3.0);
}

void test_switching_errors_name_the_field(void** /*state*/) {
  // The second agent's recovery threshold is below the stall threshold it inherits.
  const std::string two_agents =
      with_tail("[[agents]]\n"                                                          // 15
                "id = 2\n"                                                              // 16
                "start = [7.0, 5.0, 0.0]\n"                                             // 17
                "adf = { kind = \"polynomial\", amplitude = 1.0, radius_m = 1.0 }\n"    // 18
                "switching = { recover_gradient = 0.3 }\n");                            // 19
  ScenarioLoad load = load_text(two_agents);
  assert_error_count(load, 1);
  assert_error(load, kInline, 19, 34, "agents[1].switching.recover_gradient: must be > stall_gradient (0.5)");
  assert_error(load, kInline, 19, 34, "got 0.3");

  // Equal thresholds leave no hysteresis: rejected too.
  load = load_text(replace_line(two_agents, 19, "switching = { stall_gradient = 1.0, recover_gradient = 1.0 }"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 19, 56, "agents[1].switching.recover_gradient: must be > stall_gradient (1)");

  // A stall threshold above the default recovery one names the key to add.
  load = load_text(replace_line(two_agents, 19, "switching = { stall_gradient = 3.0 }"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 19, 13, "agents[1].switching.recover_gradient: must be > stall_gradient (3)");
  assert_error(load, kInline, 19, 13, "got 2 (the default)");

  // Ranges of single fields.
  load = load_text(with_tail("switching = { reach_m = 0.0 }\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 15, 25, "agents[0].switching.reach_m: must be > 0, got 0");

  load = load_text(with_tail("switching = { uncovered_share = 1.0 }\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 15, 33, "agents[0].switching.uncovered_share: must be in [0, 1), got 1");

  load = load_text(with_tail("switching = { claim_timeout_s = -1, stall_gradient = -0.1 }\n"));
  assert_error_count(load, 2);
  assert_error(load, kInline, 15, 33, "agents[0].switching.claim_timeout_s: must be ≥ 0, got -1");
  assert_error(load, kInline, 15, 54, "agents[0].switching.stall_gradient: must be ≥ 0, got -0.1");

  // In [defaults]: reported once, at the default.
  load = load_text(with_tail("[defaults]\n"                                  // 15
                             "switching = { idle_recheck_s = -5 }\n"         // 16
                             "[[agents]]\n"
                             "id = 2\n"
                             "start = [7.0, 5.0, 0.0]\n"
                             "adf = { kind = \"polynomial\", amplitude = 1.0, radius_m = 1.0 }\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 16, 32, "defaults.switching.idle_recheck_s: must be ≥ 0, got -5");

  // Typos and types.
  load = load_text(with_tail("switching = { stall_gradiant = 0.1 }\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 15, 15,
               "unknown key 'stall_gradiant' in agents[0].switching (did you mean 'stall_gradient'?)");

  load = load_text(with_tail("switching = { reach_m = \"1\" }\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 15, 25, "agents[0].switching.reach_m: expected a number, got a string");

  load = load_text(with_tail("switching = 0.5\n"));
  assert_error_count(load, 1);
  assert_error(load, kInline, 15, 13, "agents[0].switching: expected a table, got a floating-point number");
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_complete_file_reads_every_value),
      cmocka_unit_test(test_minimal_file_gets_the_defaults),
      cmocka_unit_test(test_sinusoid_density),
      cmocka_unit_test(test_targets_and_adf_kinds),
      cmocka_unit_test(test_coverage_tasks),
      cmocka_unit_test(test_documented_example_is_valid),
      cmocka_unit_test(test_world_of_whole_cells_within_rounding),
      cmocka_unit_test(test_syntax_error),
      cmocka_unit_test(test_wrong_types),
      cmocka_unit_test(test_missing_required_keys),
      cmocka_unit_test(test_unknown_keys),
      cmocka_unit_test(test_nan_and_inf_are_rejected),
      cmocka_unit_test(test_out_of_range_values),
      cmocka_unit_test(test_coverage_task_errors),
      cmocka_unit_test(test_world_size_must_be_whole_cells_and_fit),
      cmocka_unit_test(test_duplicate_agent_id_points_at_the_second),
      cmocka_unit_test(test_start_outside_the_world),
      cmocka_unit_test(test_fault_naming_an_unknown_agent),
      cmocka_unit_test(test_speed_rule_explains_the_largest_speed),
      cmocka_unit_test(test_error_inherited_from_defaults_is_reported_once),
      cmocka_unit_test(test_several_errors_in_file_order),
      cmocka_unit_test(test_missing_file),
      cmocka_unit_test(test_raster_errors_name_the_csv_line),
      cmocka_unit_test(test_raster_file_missing),
      cmocka_unit_test(test_loader_never_throws),
      cmocka_unit_test(test_error_to_string),
      cmocka_unit_test(test_comms_table_reads_every_value),
      cmocka_unit_test(test_comms_errors),
      cmocka_unit_test(test_waypoint_gain_merges_with_defaults),
      cmocka_unit_test(test_switching_merges_with_defaults),
      cmocka_unit_test(test_switching_errors_name_the_field),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
