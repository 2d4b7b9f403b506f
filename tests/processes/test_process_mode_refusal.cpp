// What process mode refuses before it starts anything: a team whose agents have different
// gains (the Mission carries one set), more tiles per tick than a dfagent's link sends in one
// round, agents whose consensus rounds differ (the world paces one set for the team). The same
// team with equal gains, 16 tiles per tick and the team's [connectivity] is accepted.
#include <string>

#include "processes/process_runner.hpp"
#include "scenario/scenario.hpp"
#include "dfcov_test.hpp"  // last

namespace {

std::string team(const char* second_agent_gains) {
  return std::string(R"(name = "g"
[world]
origin_m = [0.0, 0.0]
size_m = [10.0, 10.0]
cell_m = 0.5
[time]
duration_s = 1.0
period_s = 0.05
[task]
kind = "uniform"
level = 1.0
[defaults]
gains = { coverage = 1.0, collision = 1.0 }
[[agents]]
id = 1
dynamics = "single_integrator"
start = [1.0, 1.0, 0.0]
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 3.0 }
[[agents]]
id = 2
dynamics = "single_integrator"
start = [5.0, 5.0, 0.0]
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 3.0 }
)") + second_agent_gains;
}

void equal_gains_are_accepted(void** /*state*/) {
  const auto load = dfcov::sim::load_scenario_text(team(""), "equal.toml");
  assert_true(load.scenario.has_value());
  assert_string_equal(dfcov::sim::process_mode_refusal(*load.scenario).c_str(), "");
}

void different_gains_are_refused_by_name(void** /*state*/) {
  const auto load = dfcov::sim::load_scenario_text(team("gains = { coverage = 2.0, collision = 1.0 }\n"), "differ.toml");
  for (const auto& e : load.errors) std::printf("%s\n", e.to_string().c_str());
  assert_true(load.scenario.has_value());
  const std::string refusal = dfcov::sim::process_mode_refusal(*load.scenario);
  std::printf("%s\n", refusal.c_str());
  assert_true(refusal.find("agent 2 has gains other than agent 1's") != std::string::npos);
}

void more_tiles_per_tick_than_the_link_sends_are_refused(void** /*state*/) {
  const auto fits = dfcov::sim::load_scenario_text(team("[comms]\ntiles_per_tick = 16\n"), "fits.toml");
  assert_true(fits.scenario.has_value());
  assert_string_equal(dfcov::sim::process_mode_refusal(*fits.scenario).c_str(), "");
  const auto load = dfcov::sim::load_scenario_text(team("[comms]\ntiles_per_tick = 17\n"), "tiles.toml");
  assert_true(load.scenario.has_value());
  const std::string refusal = dfcov::sim::process_mode_refusal(*load.scenario);
  std::printf("%s\n", refusal.c_str());
  assert_true(refusal.find("at most 16 tiles per tick") != std::string::npos);
}

void connectivity_other_than_the_team_is_refused(void** /*state*/) {
  const auto load = dfcov::sim::load_scenario_text(team("[connectivity]\nenabled = true\n"), "connect.toml");
  for (const auto& e : load.errors) std::printf("%s\n", e.to_string().c_str());
  assert_true(load.scenario.has_value());
  assert_string_equal(dfcov::sim::process_mode_refusal(*load.scenario).c_str(), "");
  // A file cannot say it ([connectivity] is the team's), a program that builds a scenario can.
  dfcov::sim::Scenario rounds = *load.scenario;
  rounds.agents[1].config.connectivity.rounds_per_period += 1;
  std::string refusal = dfcov::sim::process_mode_refusal(rounds);
  std::printf("%s\n", refusal.c_str());
  assert_true(refusal.find("agent 2 has connectivity control other than agent 1's") != std::string::npos);
  dfcov::sim::Scenario off = *load.scenario;
  off.agents[1].config.connectivity.enabled = false;
  refusal = dfcov::sim::process_mode_refusal(off);
  assert_true(refusal.find("agent 2 has connectivity control other than agent 1's") != std::string::npos);
  // A leader is the one difference an agent may have.
  dfcov::sim::Scenario leader = *load.scenario;
  leader.agents[0].config.connectivity.leader = true;
  assert_string_equal(dfcov::sim::process_mode_refusal(leader).c_str(), "");
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(equal_gains_are_accepted),
                                     cmocka_unit_test(different_gains_are_refused_by_name),
                                     cmocka_unit_test(more_tiles_per_tick_than_the_link_sends_are_refused),
                                     cmocka_unit_test(connectivity_other_than_the_team_is_refused)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
