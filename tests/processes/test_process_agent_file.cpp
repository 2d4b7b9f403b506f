// The agent file dfsim writes from a scenario (host_sim/processes/agent_file.cpp) is the one
// dfagent reads (firmware/agent/agent_file.cpp): written from a scenario with [connectivity]
// and a leader, parsed back, every connectivity value is the scenario's — each real key of
// ctrl::kConnectivityRealFields bit for bit, walked from the table on both sides and here.
// The same for [obstacles]: the scenario's radii and speed bound, and every other number of
// ctrl::ObstacleParams, each row of agent::kObstacleFields bit for bit. And for robots with
// mass: every row of agent::kDriftFields and the law, torque mode on the right base, and the
// wheel torque limit.
#include <cmath>
#include <string>

#include "dfcov/agent/agent_file.hpp"
#include "dfcov/agent/drift_fields.hpp"
#include "dfcov/agent/obstacle_fields.hpp"
#include "processes/agent_file.hpp"
#include "scenario/scenario.hpp"
#include "dfcov_test.hpp"  // last

namespace {

// The agent file dfsim writes for `spec`, read back by dfagent's own reader.
dfcov::agent::AgentSettings written_and_read_back(const dfcov::sim::Scenario& scenario,
                                                  const dfcov::sim::AgentSpec& spec) {
  dfcov::sim::AgentFileOptions options;
  options.can_interface = "vcan0";
  const std::string text = dfcov::sim::agent_file_text(scenario, spec, options);
  dfcov::agent::AgentSettings settings;
  const std::string error = dfcov::agent::parse_agent_text(text, "agent.toml", {}, settings);
  if (!error.empty()) std::printf("%s\n%s", text.c_str(), error.c_str());
  assert_string_equal(error.c_str(), "");
  return settings;
}


namespace ctrl = dfcov::ctrl;

const char* const kScenario = R"(name = "c"
[world]
origin_m = [0.0, 0.0]
size_m = [40.0, 10.0]
cell_m = 0.5
[time]
duration_s = 1.0
period_s = 0.04
[task]
kind = "uniform"
level = 1.0
[defaults]
gains = { coverage = 1.0, collision = 1.0 }
dynamics = "unicycle"
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 3.0 }
[connectivity]
enabled = true
rounds_per_period = 6
weight_sigma_m = 11.3
fade_share = 0.7
k1 = 3.3
k3 = 9.1
consensus_kp = 33.0
barrier_epsilon = 0.07
barrier_gain = 12.5
message_timeout_s = 0.3
[[agents]]
id = 1
start = [1.0, 1.0, 0.0]
leader = true
[[agents]]
id = 2
start = [12.0, 5.0, 0.0]
[[agents]]
id = 3
start = [24.0, 5.0, 0.0]
)";

void written_connectivity_is_read_back_unchanged(void** /*state*/) {
  const auto load = dfcov::sim::load_scenario_text(kScenario, "c.toml");
  for (const auto& e : load.errors) std::printf("%s\n", e.to_string().c_str());
  assert_true(load.scenario.has_value());
  for (const dfcov::sim::AgentSpec& spec : load.scenario->agents) {
    const dfcov::agent::AgentSettings settings = written_and_read_back(*load.scenario, spec);
    const ctrl::ConnectivityParams& want = spec.config.connectivity;
    const ctrl::ConnectivityParams& got = settings.robot.connectivity;
    assert_true(got.enabled);
    assert_int_equal(got.leader, spec.config.id == 1);
    assert_int_equal(got.team_size, 3);
    // Every agent waits for the two others before it moves (docs/agent.md, "Waiting for the team").
    assert_int_equal(settings.comms.wait_for_neighbours, 2);
    assert_int_equal(got.rounds_per_period, 6);
    for (const ctrl::ConnectivityRealField& f : ctrl::kConnectivityRealFields) {
      if (got.*f.member != want.*f.member) std::printf("%s: %.17g != %.17g\n", f.key, got.*f.member, want.*f.member);
      assert_true(got.*f.member == want.*f.member);
    }
    // Not only the defaults went through: the scenario changed some.
    assert_true(got.barrier_gain == 12.5);
  }
}

const char* const kObstacleScenario = R"(name = "o"
[world]
origin_m = [0.0, 0.0]
size_m = [40.0, 20.0]
cell_m = 0.5
[time]
duration_s = 1.0
period_s = 0.05
[task]
kind = "effective"
required_coverage = 1.0
[collision]
obstacle_safety_m = 0.35
obstacle_detection_m = 1.45
[defaults]
gains = { coverage = 1.0, collision = 1.0 }
limits = { max_speed_mps = 1.5, max_turn_radps = 2.0 }
sensor = { beams = 16, range_m = 5.0, rate_hz = 20.0 }
[obstacles_defaults]
speed_bound_mps = 0.3
[[obstacles]]
kind = "circle"
center_m = [20.0, 10.0]
radius_m = 2.0
velocity_mps = [0.25, 0.0]
[[agents]]
id = 1
dynamics = "single_integrator"
start = [3.0, 3.0, 0.0]
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 3.0 }
)";

void written_obstacle_params_are_read_back_unchanged(void** /*state*/) {
  const auto load = dfcov::sim::load_scenario_text(kObstacleScenario, "o.toml");
  for (const auto& e : load.errors) std::printf("%s\n", e.to_string().c_str());
  assert_true(load.scenario.has_value());
  dfcov::sim::AgentSpec spec = load.scenario->agents.front();
  // The scenario sets the radii and the speed bound; the rest is the controller's default,
  // moved here so that a key the writer forgot cannot pass as a default read back.
  assert_true(spec.config.obstacles.radii.safety_m == 0.35);
  assert_true(spec.config.obstacles.radii.detection_m == 1.45);
  assert_true(spec.config.obstacles.speed_bound_mps == 0.3);
  ctrl::ObstacleParams& want = spec.config.obstacles;
  want.gain = 1.7;
  want.memory.resolution_m = 0.13;
  want.memory.erase_width_m = 0.06;
  want.memory.timeout_s = 6.25;
  want.memory.static_after_s = 0.7;
  const dfcov::agent::AgentSettings settings = written_and_read_back(*load.scenario, spec);
  const ctrl::ObstacleParams defaults;
  for (const dfcov::agent::ObstacleField& f : dfcov::agent::kObstacleFields) {
    const double got = dfcov::agent::value_of(f, settings.robot.obstacles);
    const double wanted = dfcov::agent::value_of(f, want);
    if (got != wanted) std::printf("%s: %.17g != %.17g\n", f.key, got, wanted);
    assert_true(got == wanted);
    assert_true(got != dfcov::agent::value_of(f, defaults));
  }
}

const char* const kDriftScenario = R"(name = "d"
[world]
origin_m = [0.0, 0.0]
size_m = [20.0, 20.0]
cell_m = 0.5
[time]
duration_s = 1.0
period_s = 0.05
[task]
kind = "uniform"
level = 1.0
[collision]
safety_m = 0.5
detection_m = 1.5
[defaults]
gains = { coverage = 1.0, collision = 1.0 }
limits = { max_speed_mps = 0.9, max_turn_radps = 1.5, max_accel_mps2 = 2.0, max_turn_accel_radps2 = 4.0, max_force_n = 25.0, max_torque_nm = 3.0 }
body = { mass_kg = 10.0, inertia_kgm2 = 0.5 }
drift = { damping_per_s = 1.5, tracking_per_s = 3.0 }
law = "cooperative_game"
resources = { linear = 0.7, turn = 0.9 }
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 2.0 }
[[agents]]
id = 1
dynamics = "double_integrator"
start = [2.0, 2.0, 0.0]
[[agents]]
id = 2
dynamics = "dynamic_unicycle"
start = [6.0, 2.0, 0.5]
)";

void written_drift_params_are_read_back_unchanged(void** /*state*/) {
  const auto load = dfcov::sim::load_scenario_text(kDriftScenario, "d.toml");
  for (const auto& e : load.errors) std::printf("%s\n", e.to_string().c_str());
  assert_true(load.scenario.has_value());
  for (const dfcov::sim::AgentSpec& spec : load.scenario->agents) {
    const dfcov::agent::AgentSettings settings = written_and_read_back(*load.scenario, spec);
    assert_int_equal(static_cast<int>(settings.robot.dynamics), static_cast<int>(spec.config.dynamics));
    assert_int_equal(static_cast<int>(settings.robot.law), static_cast<int>(ctrl::ControlLaw::cooperative_game));
    for (const dfcov::agent::DriftField& f : dfcov::agent::kDriftFields) {
      const double got = dfcov::agent::value_of(f, settings.robot);
      const double wanted = dfcov::agent::value_of(f, spec.config);
      if (got != wanted) std::printf("%s.%s: %.17g != %.17g\n", f.group, f.key, got, wanted);
      assert_true(got == wanted);
    }
    assert_true(settings.robot.limits.max_force_n == 25.0);
    assert_true(settings.robot.resources.turn == 0.9);
    // Torque drives on the base of the dynamics.
    const bool unicycle = spec.config.id == 2;
    assert_int_equal(static_cast<int>(settings.can.control_mode), static_cast<int>(dfcov::drive::ControlMode::torque));
    assert_int_equal(static_cast<int>(settings.can.base), static_cast<int>(unicycle ? dfcov::agent::BaseKindSetting::differential
                                                                                      : dfcov::agent::BaseKindSetting::mecanum));
    // F = m·min(a, F_max/m) = 20 N and τ = J·min(α, τ_max/J) = 2 N·m in the worst direction,
    // with 50 % margin: mecanum r/4·(√2·F + τ/(a + b)), differential r/2·(F + 2τ/track).
    const double want_nm = unicycle ? 1.5 * 0.05 / 2.0 * (20.0 + 2.0 * 2.0 / 0.3)
                                    : 1.5 * 0.05 / 4.0 * (std::sqrt(2.0) * 20.0 + 2.0 / 0.3);
    std::printf("agent %u: max_wheel_torque_nm %.6f (want %.6f)\n", spec.config.id, settings.can.max_wheel_torque_nm, want_nm);
    assert_true(std::fabs(settings.can.max_wheel_torque_nm - want_nm) < 1e-9);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(written_connectivity_is_read_back_unchanged),
                                     cmocka_unit_test(written_obstacle_params_are_read_back_unchanged),
                                     cmocka_unit_test(written_drift_params_are_read_back_unchanged)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
