// The agent file loader (firmware/agent/agent_file.hpp): every key of docs/processes.md lands in
// AgentSettings; unknown keys, wrong types and bad values are errors naming FILE:LINE:COLUMN;
// command-line overrides win over the file. [connectivity] and [obstacles] are written here from
// the tables their readers walk (ctrl::kConnectivityRealFields, agent::kObstacleFields).
#include <algorithm>
#include <sstream>
#include <string>

#include "dfcov/agent/agent_file.hpp"
#include "dfcov/agent/obstacle_fields.hpp"
#include "dfcov/controller/connect/connectivity_params.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::agent::AgentSettings;
using dfcov::agent::ClockKind;
using dfcov::agent::parse_agent_text;
using dfcov::agent::SettingsOverrides;
namespace ctrl = dfcov::ctrl;

// docs/processes.md's example, with every value changed from its default.
const char* const kFull = R"(agent_id = 3

[loop]
clock = "monotonic"
period_s = 0.02

[dds]
domain_id = 7

[can]
interface = "vcan3"
base = "mecanum"
nodes = [1, 2, 3, 4]
wheel_radius_m = 0.06
track_width_m = 0.31
half_wheelbase_m = 0.16
half_track_m = 0.17
max_wheel_revps = 12.0
heartbeat_timeout_s = 0.4
heartbeat_period_s = 0.2
encoder_period_s = 0.005
watchdog = "trust"
drive_watchdog_timeout_s = 0.3
watchdog_timeout_endpoint = 300
enable_watchdog_endpoint = 301
recovery_max_attempts = 0

[robot]
dynamics = "single_integrator"
steering = "direct"
look_ahead_m = 0.6
max_speed_mps = 0.8
max_turn_radps = 1.2
collision_radius_m = 0.4
comms_radius_m = 4.0
guard_share = 0.4
start_x_m = 1.5
start_y_m = -2.0
start_theta_rad = 0.3

[adf]
kind = "field_of_view"
amplitude = 2.0
sigma_x_m = 1.1
sigma_y_m = 1.2
fov_slope_per_m = 3.0
fov_angle_rad = 1.0
radius_m = 1.3
window_sigmas = 3.5

[switching]
stall_gradient = 0.4
recover_gradient = 1.5
reach_m = 0.8
uncovered_share = 0.03
claim_exclusion_m = 8.0
claim_timeout_s = 4.0
idle_recheck_s = 6.0

[comms]
range_m = 12.0
neighbour_timeout_s = 2.0
tiles_per_tick = 3
wait_for_neighbours = 11
)";

std::string load(const std::string& text, AgentSettings& s, const SettingsOverrides& o = {}) {
  return parse_agent_text(text, "agent.toml", o, s);
}

void every_key_is_read(void** /*state*/) {
  AgentSettings s;
  const std::string error = load(kFull, s);
  assert_string_equal(error.c_str(), "");
  assert_int_equal(s.agent_id, 3);
  assert_int_equal(s.robot.id, 3);
  assert_int_equal(static_cast<int>(s.clock), static_cast<int>(ClockKind::monotonic));
  assert_close(s.period_s, 0.02, 0.0, 0.0);
  assert_close(s.robot.period_s, 0.02, 0.0, 0.0);
  assert_int_equal(s.domain_id, 7);
  assert_string_equal(s.can.interface_name.data(), "vcan3");
  assert_int_equal(static_cast<int>(s.can.base), 1);
  assert_int_equal(s.can.nodes.size(), 4);
  assert_int_equal(s.can.nodes[3], 4);
  assert_close(s.can.wheel_radius_m, 0.06, 0.0, 0.0);
  assert_close(s.can.track_width_m, 0.31, 0.0, 0.0);
  assert_close(s.can.half_wheelbase_m, 0.16, 0.0, 0.0);
  assert_close(s.can.half_track_m, 0.17, 0.0, 0.0);
  assert_close(s.can.max_wheel_revps, 12.0, 0.0, 0.0);
  assert_close(s.can.heartbeat_timeout_s, 0.4, 0.0, 0.0);
  assert_close(s.can.heartbeat_period_s, 0.2, 0.0, 0.0);
  assert_close(s.can.encoder_period_s, 0.005, 0.0, 0.0);
  assert_int_equal(static_cast<int>(s.can.watchdog), static_cast<int>(dfcov::drive::WatchdogPolicy::trust_drive_config));
  assert_close(s.can.drive_watchdog_timeout_s, 0.3, 0.0, 0.0);
  assert_int_equal(s.can.watchdog_timeout_endpoint, 300);
  assert_int_equal(s.can.enable_watchdog_endpoint, 301);
  assert_int_equal(s.can.recovery_max_attempts, 0);
  assert_int_equal(static_cast<int>(s.robot.dynamics), static_cast<int>(ctrl::DynamicsKind::single_integrator));
  assert_int_equal(static_cast<int>(s.robot.steering), static_cast<int>(ctrl::Steering::direct));
  assert_close(s.robot.look_ahead_m, 0.6, 0.0, 0.0);
  assert_close(s.robot.limits.max_speed_mps, 0.8, 0.0, 0.0);
  assert_close(s.robot.limits.max_turn_radps, 1.2, 0.0, 0.0);
  assert_close(s.robot.radii.safety_m, 0.4, 0.0, 0.0);
  assert_close(s.robot.radii.detection_m, 4.0, 0.0, 0.0);
  assert_close(s.robot.guard_share, 0.4, 0.0, 0.0);
  assert_close(s.start.x_m, 1.5, 0.0, 0.0);
  assert_close(s.start.y_m, -2.0, 0.0, 0.0);
  assert_close(s.start.theta_rad, 0.3, 0.0, 0.0);
  assert_int_equal(static_cast<int>(s.robot.adf.kind), static_cast<int>(ctrl::AdfKind::field_of_view));
  assert_close(s.robot.adf.amplitude, 2.0, 0.0, 0.0);
  assert_close(s.robot.adf.sigma_x_m, 1.1, 0.0, 0.0);
  assert_close(s.robot.adf.sigma_y_m, 1.2, 0.0, 0.0);
  assert_close(s.robot.adf.fov_slope_per_m, 3.0, 0.0, 0.0);
  assert_close(s.robot.adf.fov_angle_rad, 1.0, 0.0, 0.0);
  assert_close(s.robot.adf.radius_m, 1.3, 0.0, 0.0);
  assert_close(s.robot.adf.window_sigmas, 3.5, 0.0, 0.0);
  assert_close(s.robot.switching.stall_gradient, 0.4, 0.0, 0.0);
  assert_close(s.robot.switching.recover_gradient, 1.5, 0.0, 0.0);
  assert_close(s.robot.switching.reach_m, 0.8, 0.0, 0.0);
  assert_close(s.robot.switching.uncovered_share, 0.03, 0.0, 0.0);
  assert_close(s.robot.switching.claim_exclusion_m, 8.0, 0.0, 0.0);
  assert_close(s.robot.switching.claim_timeout_s, 4.0, 0.0, 0.0);
  assert_close(s.robot.switching.idle_recheck_s, 6.0, 0.0, 0.0);
  assert_close(s.comms.range_m, 12.0, 0.0, 0.0);
  assert_close(s.comms.neighbour_timeout_s, 2.0, 0.0, 0.0);
  assert_int_equal(s.comms.tiles_per_tick, 3);
  assert_int_equal(s.comms.wait_for_neighbours, 11);
}

void overrides_win(void** /*state*/) {
  AgentSettings s;
  SettingsOverrides o;
  o.agent_id = 12;
  o.domain_id = 44;
  o.can_interface = "";
  assert_string_equal(load(kFull, s, o).c_str(), "");
  assert_int_equal(s.agent_id, 12);
  assert_int_equal(s.robot.id, 12);
  assert_int_equal(s.domain_id, 44);
  assert_true(s.can.ideal());
}

// The error names the file, the line and the key.
void expect_error(const std::string& text, const std::string& where, const std::string& what) {
  AgentSettings s;
  s.agent_id = 999;
  const std::string error = load(text, s);
  std::printf("%s", error.c_str());
  assert_true(error.find(where) != std::string::npos);
  assert_true(error.find(what) != std::string::npos);
  assert_int_equal(s.agent_id, 999);  // nothing is half-loaded
}

// Found by fuzz_agent_text: the TOML parser's message quoted the newline it stopped at, and a
// quoted key may hold one too, which split one problem over two lines.
void every_problem_is_one_line_whatever_the_file_quotes(void** /*state*/) {
  for (const char* text : {"agent_id = i\n", "agent_id = 1\n\"max\\nspeed\" = 2\n"}) {
    AgentSettings s;
    const std::string error = load(text, s);
    std::printf("%s", error.c_str());
    assert_int_equal(std::count(error.begin(), error.end(), '\n'), 1);
    assert_true(error.rfind("agent.toml:", 0) == 0);
    assert_true(error.find("\\n") != std::string::npos);  // the newline, written as an escape
  }
}

void unknown_keys_and_bad_values_are_errors_with_lines(void** /*state*/) {
  expect_error("agent_id = 1\n[loop]\nperiod = 0.05\n", "agent.toml:3:", "unknown key 'loop.period'");
  expect_error("agent_id = 1\nspeed = 2\n", "agent.toml:2:", "unknown key 'speed'");
  expect_error("agent_id = 1\n[robots]\n", "agent.toml:2:", "unknown key 'robots'");
  expect_error("agent_id = 1\n[loop]\nclock = \"fast\"\n", "agent.toml:3:", "'loop.clock' must be one of");
  expect_error("agent_id = 1\n[loop]\nperiod_s = -0.05\n", "agent.toml:3:", "'loop.period_s' must be > 0");
  expect_error("agent_id = 1\n[robot]\nmax_speed_mps = \"fast\"\n", "agent.toml:3:", "must be a number");
  expect_error("agent_id = 1\n[adf]\nsigma_x_m = nan\n", "agent.toml:3:", "must be finite");
  // The ranges are the controller's table (kAdfRealFields), checked for every kind.
  expect_error("agent_id = 1\n[adf]\nkind = \"gaussian\"\nradius_m = 0\n", "agent.toml:4:",
               "'adf.radius_m' must be in [1e-06, 10000]");
  expect_error("agent_id = 1\n[adf]\namplitude = 2e6\n", "agent.toml:3:", "'adf.amplitude' must be in (0, 1e+06]");
  expect_error("agent_id = -4\n", "agent.toml:1:", "'agent_id' must be in 0..65535");
  expect_error("agent_id = 1\n[can]\ninterface = \"vcan0\"\nnodes = [1, 2, 3]\n", "agent.toml:4:", "needs 2 node ids");
  expect_error("agent_id = 1\n[can]\nnodes = [1, 64]\n", "agent.toml:3:", "0..63");
  expect_error("agent_id = 1\n[can]\nwatchdog = \"off\"\n", "agent.toml:3:", "'can.watchdog' must be one of");
  expect_error("agent_id = 1\n[can]\nrecovery_max_attempts = 9\n", "agent.toml:3:", "must be in 0..8");
  expect_error("agent_id = 1\n[can]\ndrive_watchdog_timeout_s = 0\n", "agent.toml:3:", "must be > 0");
  expect_error("agent_id = 1\n[can]\nencoder_period_s = 0\n", "agent.toml:3:", "'can.encoder_period_s' must be > 0");
  expect_error("agent_id = 1\n[can]\nheartbeat_timeout_s = 2.0\nheartbeat_period_s = 0.6\n", "agent.toml:4:",
               "'can.heartbeat_period_s' must be at most 0.5");
  expect_error("agent_id = 1\n[can]\nheartbeat_period_s = 0.2\n", "agent.toml:3:",
               "'can.heartbeat_timeout_s' must be at least twice 'can.heartbeat_period_s'");
  expect_error("agent_id = 1\n[can]\nheartbeat_timeout_s = 0.15\n", "agent.toml:3:",
               "'can.heartbeat_timeout_s' must be at least twice");
  expect_error("agent_id = 1\n[comms]\ntiles_per_tick = 1.5\n", "agent.toml:3:", "must be an integer");
  expect_error("agent_id = 1\n[comms]\nwait_for_neighbours = 33\n", "agent.toml:3:", "must be in 0..32");
  expect_error("agent_id = 1\n[loop]\nclock = \n", "agent.toml:3:", "");  // a TOML syntax error
  expect_error("[loop]\n", "agent.toml", "'agent_id' is required");
  // Rules across keys are the controller's: reported for the file as a whole.
  expect_error("agent_id = 1\n[robot]\ncollision_radius_m = 3.0\ncomms_radius_m = 2.0\n", "agent.toml:4:",
               "'robot.comms_radius_m' must be greater than collision_radius_m");
  expect_error("agent_id = 1\n[robot]\ndynamics = \"unicycle\"\n[can]\ninterface = \"vcan0\"\nbase = \"mecanum\"\n"
               "nodes = [1, 2, 3, 4]\n", "agent.toml:6:", "needs robot.dynamics = \"single_integrator\"");
  expect_error("agent_id = 1\n[robot]\nmax_speed_mps = 100.0\n", "agent.toml:3:", "above what the safety guard allows");
  expect_error("agent_id = 1\n[switching]\nrecover_gradient = 0.1\n", "agent.toml:3:", "greater than stall_gradient");
  // Whatever else the controller refuses is still refused, for the file as a whole.
  expect_error("agent_id = 1\n[robot]\nguard_share = 1.5\n", "agent.toml: ", "the settings are rejected");
}

// The [connectivity] table, written from ctrl::kConnectivityRealFields: every real key at 1.1 ×
// its default (inside every row's range, and k1 < k3 still holds), the others changed too.
std::string connectivity_text(const ctrl::ConnectivityParams& p, const std::string& extra = "") {
  std::ostringstream o;
  o.precision(17);
  o << "agent_id = 4\n[connectivity]\nenabled = " << (p.enabled ? "true" : "false")
    << "\nleader = " << (p.leader ? "true" : "false") << "\nteam_size = " << p.team_size
    << "\nrounds_per_period = " << p.rounds_per_period << "\n";
  for (const ctrl::ConnectivityRealField& f : ctrl::kConnectivityRealFields) o << f.key << " = " << p.*f.member << "\n";
  o << extra;
  return o.str();
}

ctrl::ConnectivityParams changed_connectivity() {
  ctrl::ConnectivityParams p;
  p.enabled = true;
  p.leader = true;
  p.team_size = 6;
  p.rounds_per_period = 3;
  for (const ctrl::ConnectivityRealField& f : ctrl::kConnectivityRealFields) p.*f.member *= 1.1;
  return p;
}

void every_connectivity_key_is_read(void** /*state*/) {
  const ctrl::ConnectivityParams want = changed_connectivity();
  AgentSettings s;
  assert_string_equal(load(connectivity_text(want), s).c_str(), "");
  const ctrl::ConnectivityParams& got = s.robot.connectivity;
  assert_true(got.enabled);
  assert_true(got.leader);
  assert_int_equal(got.team_size, 6);
  assert_int_equal(got.rounds_per_period, 3);
  const ctrl::ConnectivityParams defaults;
  for (const ctrl::ConnectivityRealField& f : ctrl::kConnectivityRealFields) {
    assert_true(got.*f.member == want.*f.member);
    assert_true(got.*f.member != defaults.*f.member);  // the key really moved the value
  }
  // Without the table: the controller's defaults, off.
  assert_string_equal(load("agent_id = 4\n", s).c_str(), "");
  assert_false(s.robot.connectivity.enabled);
}

void connectivity_errors_name_the_key(void** /*state*/) {
  const ctrl::ConnectivityParams good = changed_connectivity();
  expect_error(connectivity_text(good, "speed = 1.0\n"), "agent.toml:", "unknown key 'connectivity.speed'");
  // A row's own range, with its meaning: the first bounded row, at twice its maximum.
  for (const ctrl::ConnectivityRealField& f : ctrl::kConnectivityRealFields) {
    if (f.max >= ctrl::kConnectivityUnbounded) continue;
    ctrl::ConnectivityParams p = good;
    p.*f.member = 2.0 * f.max;
    expect_error(connectivity_text(p), "agent.toml:", "'connectivity." + std::string(f.key) + "' must be in");
    expect_error(connectivity_text(p), "agent.toml:", f.doc);
    break;
  }
  // Every row refuses a value below its minimum.
  for (const ctrl::ConnectivityRealField& f : ctrl::kConnectivityRealFields) {
    ctrl::ConnectivityParams p = good;
    p.*f.member = f.min - 1.0;
    expect_error(connectivity_text(p), "agent.toml:", "'connectivity." + std::string(f.key) + "' must be");
  }
  expect_error("agent_id = 4\n[connectivity]\nenabled = true\n", "agent.toml:2:",
               "'connectivity.team_size' (the team's size N, >= 2) is required");
  expect_error("agent_id = 4\n[connectivity]\nenabled = true\nteam_size = 1\n", "agent.toml:4:", "is required");
  expect_error("agent_id = 4\n[connectivity]\nenabled = 1\n", "agent.toml:3:", "must be true or false");
  expect_error("agent_id = 4\n[connectivity]\nrounds_per_period = 0\n", "agent.toml:3:",
               "'connectivity.rounds_per_period' must be in 1..");
  expect_error("agent_id = 0\n[connectivity]\nenabled = true\nteam_size = 3\n", "agent.toml:3:",
               "agent_id 0 cannot take part");
  ctrl::ConnectivityParams crossed = good;
  crossed.k1 = crossed.k3;
  expect_error(connectivity_text(crossed), "agent.toml:", "must be below");
}

// The [obstacles] table, written from agent::kObstacleFields.
std::string obstacles_text(const ctrl::ObstacleParams& p, const std::string& extra = "") {
  std::ostringstream o;
  o.precision(17);
  o << "agent_id = 4\n[obstacles]\n";
  for (const dfcov::agent::ObstacleField& f : dfcov::agent::kObstacleFields) {
    o << f.key << " = " << dfcov::agent::value_of(f, p) << "\n";
  }
  o << extra;
  return o.str();
}

// Every number away from its default, and every rule across keys still kept.
ctrl::ObstacleParams changed_obstacles() {
  ctrl::ObstacleParams p;
  p.radii.safety_m = 0.45;
  p.radii.detection_m = 1.6;
  p.gain = 2.5;
  p.speed_bound_mps = 0.3;
  p.memory.resolution_m = 0.12;
  p.memory.erase_width_m = 0.04;
  p.memory.timeout_s = 7.5;
  p.memory.static_after_s = 0.5;
  return p;
}

void every_obstacle_key_is_read(void** /*state*/) {
  const ctrl::ObstacleParams want = changed_obstacles();
  AgentSettings s;
  assert_string_equal(load(obstacles_text(want), s).c_str(), "");
  const ctrl::ObstacleParams defaults;
  for (const dfcov::agent::ObstacleField& f : dfcov::agent::kObstacleFields) {
    std::printf("obstacles.%s = %g\n", f.key, dfcov::agent::value_of(f, s.robot.obstacles));
    assert_true(dfcov::agent::value_of(f, s.robot.obstacles) == dfcov::agent::value_of(f, want));
    assert_true(dfcov::agent::value_of(f, s.robot.obstacles) != dfcov::agent::value_of(f, defaults));
  }
  // The rows reach the members they say (a table that swapped two rows would pass the above).
  assert_true(s.robot.obstacles.radii.safety_m == 0.45);
  assert_true(s.robot.obstacles.radii.detection_m == 1.6);
  assert_true(s.robot.obstacles.gain == 2.5);
  assert_true(s.robot.obstacles.speed_bound_mps == 0.3);
  assert_true(s.robot.obstacles.memory.resolution_m == 0.12);
  assert_true(s.robot.obstacles.memory.erase_width_m == 0.04);
  assert_true(s.robot.obstacles.memory.timeout_s == 7.5);
  assert_true(s.robot.obstacles.memory.static_after_s == 0.5);
  // Without the table: the controller's defaults.
  assert_string_equal(load("agent_id = 4\n", s).c_str(), "");
  for (const dfcov::agent::ObstacleField& f : dfcov::agent::kObstacleFields) {
    assert_true(dfcov::agent::value_of(f, s.robot.obstacles) == dfcov::agent::value_of(f, defaults));
  }
}

void obstacle_errors_name_the_key(void** /*state*/) {
  const ctrl::ObstacleParams good = changed_obstacles();
  expect_error(obstacles_text(good, "range_m = 5.0\n"), "agent.toml:11:", "unknown key 'obstacles.range_m'");
  // Every row refuses a negative value, on its own line, with its meaning.
  int line = 3;
  for (const dfcov::agent::ObstacleField& f : dfcov::agent::kObstacleFields) {
    ctrl::ObstacleParams p = good;
    f.value(p) = -1.0;
    const std::string where = "agent.toml:" + std::to_string(line++) + ":";
    expect_error(obstacles_text(p), where, "'obstacles." + std::string(f.key) + "' must be");
    expect_error(obstacles_text(p), where, f.doc);
  }
  ctrl::ObstacleParams inverted = good;
  inverted.radii.detection_m = inverted.radii.safety_m;
  expect_error(obstacles_text(inverted), "agent.toml:4:",
               "'obstacles.detection_m' must be greater than obstacles.safety_m");
  ctrl::ObstacleParams wide = good;
  wide.memory.erase_width_m = 0.061;
  expect_error(obstacles_text(wide), "agent.toml:8:", "'obstacles.erase_width_m' must be at most half of");
  // An obstacle faster than the guard can leave room for breaks the robot's speed rule.
  expect_error("agent_id = 1\n[robot]\nmax_speed_mps = 2.0\n[obstacles]\nspeed_bound_mps = 3.0\n", "agent.toml:3:",
               "above what the safety guard allows with this period, guard_share, radii and [obstacles]");
  expect_error("agent_id = 1\n[obstacles]\ngain = \"high\"\n", "agent.toml:3:", "must be a number");
}

void the_loop_real_time_keys_are_read_and_checked(void** /*state*/) {
  AgentSettings s;
  assert_string_equal(load("agent_id = 1\n[loop]\nlock_memory = \"require\"\npriority = 80\ncpu = 1\n", s).c_str(), "");
  assert_int_equal(static_cast<int>(s.realtime.memory_lock), static_cast<int>(dfcov::runtime::MemoryLock::require));
  assert_int_equal(s.realtime.priority, 80);
  assert_int_equal(s.realtime.cpu, 1);
  AgentSettings defaults;
  assert_string_equal(load("agent_id = 1\n", defaults).c_str(), "");
  // A development machine by default: nothing locked, the normal scheduler, any CPU.
  assert_int_equal(static_cast<int>(defaults.realtime.memory_lock), static_cast<int>(dfcov::runtime::MemoryLock::off));
  assert_int_equal(defaults.realtime.priority, 0);
  assert_int_equal(defaults.realtime.cpu, -1);
  expect_error("agent_id = 1\n[loop]\npriority = 100\n", "agent.toml:3:", "'loop.priority' must be in 0..99");
  expect_error("agent_id = 1\n[loop]\ncpu = -2\n", "agent.toml:3:", "'loop.cpu' must be in -1..1023");
  expect_error("agent_id = 1\n[loop]\nlock_memory = true\n", "agent.toml:3:", "must be one of \"off\", \"try\", \"require\"");
  // The overrun policy: held after 3 late ticks in a row, released after 20 on time, by default.
  assert_int_equal(defaults.overrun.hold_after_ticks, 3);
  assert_int_equal(defaults.overrun.release_after_ticks, 20);
  assert_string_equal(
      load("agent_id = 1\n[loop]\noverrun_hold_after_ticks = 0\noverrun_release_after_ticks = 7\n", s).c_str(), "");
  assert_int_equal(s.overrun.hold_after_ticks, 0);
  assert_int_equal(s.overrun.release_after_ticks, 7);
  expect_error("agent_id = 1\n[loop]\noverrun_release_after_ticks = 0\n", "agent.toml:3:", "must be in 1..10000");
  expect_error("agent_id = 1\n[loop]\noverrun_hold_after_ticks = -1\n", "agent.toml:3:", "must be in 0..10000");
}

void the_time_base_keys_are_read_and_checked(void** /*state*/) {
  using dfcov::agent::ClockCheck;
  using dfcov::agent::TimeBase;
  AgentSettings defaults;
  assert_string_equal(load("agent_id = 1\n", defaults).c_str(), "");
  // The simulator's time, its run id 0, the check required once on the wall clock.
  assert_int_equal(static_cast<int>(defaults.time.base), static_cast<int>(TimeBase::simulator));
  assert_int_equal(static_cast<int>(defaults.time.check), static_cast<int>(ClockCheck::require));
  assert_close(defaults.time.max_clock_error_s, 0.01, 0.0, 0.0);
  assert_int_equal(defaults.time.run_id, 0);
  AgentSettings s;
  assert_string_equal(load("agent_id = 1\n[loop]\nclock = \"monotonic\"\ntime_base = \"wall\"\nclock_check = \"off\"\n"
                           "max_clock_error_s = 0.002\nrun_id = 9223372036854775807\n",
                           s)
                          .c_str(),
                      "");
  assert_int_equal(static_cast<int>(s.time.base), static_cast<int>(TimeBase::wall));
  assert_int_equal(static_cast<int>(s.time.check), static_cast<int>(ClockCheck::off));
  assert_close(s.time.max_clock_error_s, 0.002, 0.0, 0.0);
  assert_true(s.time.run_id == 9223372036854775807ULL);
  expect_error("agent_id = 1\n[loop]\ntime_base = \"wall\"\n", "agent.toml:3:", "needs loop.clock = \"monotonic\"");
  expect_error("agent_id = 1\n[loop]\nclock = \"monotonic\"\ntime_base = \"gps\"\n", "agent.toml:4:",
               "must be one of \"simulator\", \"wall\"");
  expect_error("agent_id = 1\n[loop]\nmax_clock_error_s = 1.5\n", "agent.toml:3:", "is not a synchronised clock");
  expect_error("agent_id = 1\n[loop]\nmax_clock_error_s = -0.1\n", "agent.toml:3:", "max_clock_error_s");
  expect_error("agent_id = 1\n[loop]\nrun_id = -1\n", "agent.toml:3:", "'loop.run_id' must be in 0..");
}

void defaults_need_only_an_id(void** /*state*/) {
  AgentSettings s;
  assert_string_equal(load("agent_id = 5\n", s).c_str(), "");
  assert_int_equal(s.agent_id, 5);
  assert_int_equal(static_cast<int>(s.clock), static_cast<int>(ClockKind::lockstep));
  assert_true(s.can.ideal());
  // The drive settings nobody wrote are the driver's own defaults: verify the watchdog, recover.
  assert_int_equal(static_cast<int>(s.can.watchdog), static_cast<int>(dfcov::drive::WatchdogPolicy::require_verified));
  assert_int_equal(s.can.recovery_max_attempts, dfcov::drive::AxisConfig{}.recovery_max_attempts);
  assert_true(s.can.recovery_max_attempts > 0);
  assert_string_equal(
      dfcov::agent::load_agent_file("/nonexistent/agent.toml", {}, s).c_str(), "/nonexistent/agent.toml: cannot be read\n");
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(every_key_is_read),
      cmocka_unit_test(overrides_win),
      cmocka_unit_test(unknown_keys_and_bad_values_are_errors_with_lines),
      cmocka_unit_test(every_problem_is_one_line_whatever_the_file_quotes),
      cmocka_unit_test(the_loop_real_time_keys_are_read_and_checked),
      cmocka_unit_test(every_connectivity_key_is_read),
      cmocka_unit_test(connectivity_errors_name_the_key),
      cmocka_unit_test(every_obstacle_key_is_read),
      cmocka_unit_test(obstacle_errors_name_the_key),
      cmocka_unit_test(the_time_base_keys_are_read_and_checked),
      cmocka_unit_test(defaults_need_only_an_id),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
