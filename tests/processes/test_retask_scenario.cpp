// [[retask]] in the scenario loader: the shipped retask scenario reads as deployment then
// effective coverage at 20 s, a retask out of [0, duration] or without a task is an error.
#include <string>

#include "scenario/scenario.hpp"
#include "dfcov_test.hpp"  // last

namespace {

using dfcov::sim::load_scenario_file;
using dfcov::sim::load_scenario_text;

const char* kBase = R"(name = "r"
[world]
origin_m = [0.0, 0.0]
size_m = [10.0, 10.0]
cell_m = 0.5
[time]
duration_s = 10.0
period_s = 0.05
[task]
kind = "uniform"
level = 1.0
[[agents]]
id = 1
dynamics = "single_integrator"
start = [1.0, 1.0, 0.0]
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 3.0 }
)";

void shipped_scenario_retasks_at_20_s(void** /*state*/) {
  const auto load = load_scenario_file(std::string(DFCOV_SCENARIO_DIR) + "/retask_deployment_to_effective.toml");
  for (const auto& e : load.errors) std::printf("%s\n", e.to_string().c_str());
  assert_true(load.scenario.has_value());
  const auto& s = *load.scenario;
  assert_int_equal(s.agents.size(), 4);
  assert_true(s.mission.task.kind == dfcov::ctrl::TaskKind::uniform);
  assert_int_equal(s.retasks.size(), 1);
  assert_true(s.retasks[0].at_s == 20.0);
  assert_true(s.retasks[0].task.kind == dfcov::ctrl::TaskKind::effective);
  assert_true(s.retasks[0].task.required_coverage == 1.0);
  assert_true(s.duration_s == 120.0);
}

void retasks_come_in_time_order(void** /*state*/) {
  const std::string text = std::string(kBase) +
                           "[[retask]]\nat_s = 6.0\ntask = { kind = \"uniform\", level = 2.0 }\n"
                           "[[retask]]\nat_s = 3.0\ntask = { kind = \"effective\", required_coverage = 0.5 }\n";
  const auto load = load_scenario_text(text, "t.toml");
  assert_true(load.scenario.has_value());
  assert_int_equal(load.scenario->retasks.size(), 2);
  assert_true(load.scenario->retasks[0].at_s == 3.0);
  assert_true(load.scenario->retasks[1].task.uniform_level == 2.0);
}

void bad_retasks_are_errors(void** /*state*/) {
  const auto late = load_scenario_text(std::string(kBase) + "[[retask]]\nat_s = 11.0\ntask = { kind = \"uniform\" }\n", "t.toml");
  assert_false(late.scenario.has_value());
  assert_true(late.errors.front().message.find("retask[0].at_s") != std::string::npos);
  const auto no_task = load_scenario_text(std::string(kBase) + "[[retask]]\nat_s = 1.0\n", "t.toml");
  assert_false(no_task.scenario.has_value());
  const auto bad_key = load_scenario_text(std::string(kBase) + "[[retask]]\nat_s = 1.0\nwhen = 2\ntask = { kind = \"uniform\" }\n", "t.toml");
  assert_false(bad_key.scenario.has_value());
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(shipped_scenario_retasks_at_20_s),
                                     cmocka_unit_test(retasks_come_in_time_order),
                                     cmocka_unit_test(bad_retasks_are_errors)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
