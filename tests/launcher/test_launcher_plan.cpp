// What dflaunch sends for a scenario (host_sim/launcher/mission_plan.hpp with dfsim's
// processes/mission_message.hpp): the first mission at 0, each retask at its time with the
// scenario's cost, one set of gains for the team (a team whose gains differ is refused).
#include <string>

#include "launcher/mission_plan.hpp"
#include "processes/mission_message.hpp"
#include "scenario/scenario.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::ctrl::TaskKind;

void the_plan_is_the_mission_then_each_retask(void** /*state*/) {
  dfcov::sim::ScenarioLoad load = dfcov::sim::load_scenario_file(DFCOV_PROCESS_SCENARIO_DIR "/retask_small.toml");
  assert_true(load.scenario.has_value());
  const dfcov::sim::Scenario& s = *load.scenario;
  const auto plan = dfcov::launcher::mission_plan(s);
  assert_int_equal(plan.size(), 2);
  assert_true(plan[0].at_s == 0.0);
  assert_true(plan[0].mission.task.kind == TaskKind::uniform);
  assert_true(plan[1].at_s == 2.0);
  assert_true(plan[1].mission.task.kind == TaskKind::effective);
  assert_true(plan[1].mission.task.required_coverage == 1.0);
  assert_true(plan[1].mission.cost.penalty_exponent == s.mission.cost.penalty_exponent);
  assert_string_equal(dfcov::launcher::task_kind_name(plan[1].mission.task.kind), "effective");
  assert_true(dfcov::launcher::launch_refusal(s).empty());

  const dfcov::sim::MissionMessages m = dfcov::sim::mission_messages(31234567u, s, plan[1].mission, plan[1].raster);
  assert_int_equal(m.mission.mission_id, 31234567u);
  assert_int_equal(m.mission.task_kind, 3);
  assert_true(m.mission.gain_coverage == s.agents.front().config.gains.coverage);
  assert_int_equal(m.mission.cols, s.grid.cols);
  assert_int_equal(m.mission.density_tile_count, 0);
  assert_true(m.tiles.empty());
}

void a_team_whose_gains_differ_is_refused(void** /*state*/) {
  const std::string text = R"(name = "gains"
[world]
origin_m = [0.0, 0.0]
size_m = [10.0, 10.0]
cell_m = 0.5
[time]
duration_s = 5.0
period_s = 0.05
[task]
kind = "uniform"
[collision]
safety_m = 0.5
detection_m = 1.0
[defaults]
gains = { coverage = 1.0, collision = 1.0 }
[[agents]]
id = 1
dynamics = "single_integrator"
start = [2.0, 2.0, 0.0]
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 1.0 }
[[agents]]
id = 4
dynamics = "single_integrator"
start = [6.0, 2.0, 0.0]
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 1.0 }
gains = { coverage = 2.0, collision = 1.0 }
)";
  dfcov::sim::ScenarioLoad load = dfcov::sim::load_scenario_text(text, "gains.toml");
  for (const auto& e : load.errors) std::printf("%s\n", e.to_string().c_str());
  assert_true(load.scenario.has_value());
  const std::string why = dfcov::launcher::launch_refusal(*load.scenario);
  std::printf("%s\n", why.c_str());
  assert_true(why.find("agent 4") != std::string::npos);
  assert_true(why.find("one set of gains") != std::string::npos);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(the_plan_is_the_mission_then_each_retask),
      cmocka_unit_test(a_team_whose_gains_differ_is_refused),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
