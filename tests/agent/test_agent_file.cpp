// The agent file loader (firmware/agent/agent_file.hpp): every key of docs/processes.md lands in
// AgentSettings; unknown keys, wrong types and bad values are errors naming FILE:LINE:COLUMN;
// command-line overrides win over the file.
#include <string>

#include "dfcov/agent/agent_file.hpp"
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

void unknown_keys_and_bad_values_are_errors_with_lines(void** /*state*/) {
  expect_error("agent_id = 1\n[loop]\nperiod = 0.05\n", "agent.toml:3:", "unknown key 'loop.period'");
  expect_error("agent_id = 1\nspeed = 2\n", "agent.toml:2:", "unknown key 'speed'");
  expect_error("agent_id = 1\n[robots]\n", "agent.toml:2:", "unknown key 'robots'");
  expect_error("agent_id = 1\n[loop]\nclock = \"fast\"\n", "agent.toml:3:", "'loop.clock' must be one of");
  expect_error("agent_id = 1\n[loop]\nperiod_s = -0.05\n", "agent.toml:3:", "'loop.period_s' must be > 0");
  expect_error("agent_id = 1\n[robot]\nmax_speed_mps = \"fast\"\n", "agent.toml:3:", "must be a number");
  expect_error("agent_id = 1\n[adf]\nsigma_x_m = nan\n", "agent.toml:3:", "must be finite");
  expect_error("agent_id = -4\n", "agent.toml:1:", "'agent_id' must be in 0..65535");
  expect_error("agent_id = 1\n[can]\ninterface = \"vcan0\"\nnodes = [1, 2, 3]\n", "agent.toml:4:", "needs 2 node ids");
  expect_error("agent_id = 1\n[can]\nnodes = [1, 64]\n", "agent.toml:3:", "0..63");
  expect_error("agent_id = 1\n[comms]\ntiles_per_tick = 1.5\n", "agent.toml:3:", "must be an integer");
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

void defaults_need_only_an_id(void** /*state*/) {
  AgentSettings s;
  assert_string_equal(load("agent_id = 5\n", s).c_str(), "");
  assert_int_equal(s.agent_id, 5);
  assert_int_equal(static_cast<int>(s.clock), static_cast<int>(ClockKind::lockstep));
  assert_true(s.can.ideal());
  assert_string_equal(
      dfcov::agent::load_agent_file("/nonexistent/agent.toml", {}, s).c_str(), "/nonexistent/agent.toml: cannot be read\n");
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(every_key_is_read),
      cmocka_unit_test(overrides_win),
      cmocka_unit_test(unknown_keys_and_bad_values_are_errors_with_lines),
      cmocka_unit_test(defaults_need_only_an_id),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
