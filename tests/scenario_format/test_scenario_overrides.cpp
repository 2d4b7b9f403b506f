// --set KEY=VALUE (scenario/scenario_override.hpp): an override reaches exactly the checks a
// value in the file meets, says which override an error came from, and the text a run keeps
// reads back to the same scenario.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers
#include "scenario_test_support.hpp"

namespace {

using dfcov::sim::ScenarioOverride;
using dfcov::sim::SweepAxis;

const char* const kFile = DFCOV_SCENARIO_TEST_DATA "/two_agents.toml";

dfcov::sim::ScenarioLoad load_with(const std::vector<ScenarioOverride>& overrides) {
  return dfcov::sim::load_scenario_file(kFile, overrides);
}

ScenarioOverride parsed(const char* text) {
  std::string error;
  const auto o = dfcov::sim::parse_override(text, error);
  if (!o) {
    print_message("'%s' did not parse: %s\n", text, error.c_str());
    fail();
  }
  return *o;
}

void overrides_change_values_in_tables_and_arrays(void** /*state*/) {
  const auto load = load_with({parsed("time.duration_s=4.5"), parsed("agents[1].start=[12.0, 3.0, 1.0]"),
                               parsed("defaults.gains.coverage = 2.5"), parsed("task.required_coverage=3")});
  assert_scenario_valid(load);
  const auto& s = *load.scenario;
  assert_true(s.duration_s == 4.5);
  assert_true(s.agents[1].start.x_m == 12.0 && s.agents[1].start.y_m == 3.0 && s.agents[1].start.theta_rad == 1.0);
  assert_true(s.agents[0].start.x_m == 8.0);  // the other entry untouched
  assert_true(s.agents[0].config.gains.coverage == 2.5 && s.agents[1].config.gains.coverage == 2.5);
  assert_true(s.mission.task.required_coverage == 3.0);  // an integer where a number is expected
  assert_int_equal(s.overrides.size(), 4);
}

void an_override_may_add_an_optional_key_and_table(void** /*state*/) {
  const auto load = load_with({parsed("comms.range_m=12.5"), parsed("time.log_every_steps=5")});
  assert_scenario_valid(load);
  assert_true(load.scenario->comms.range_m == 12.5);
  assert_int_equal(load.scenario->log_every_steps, 5);
  // The loader's cross-checks see overrides too: a leader needs a [connectivity] table.
  const auto leader = load_with({parsed("agents[0].leader=true")});
  assert_scenario_error(leader, kFile, 0, 0, "--set agents[0].leader=true: agents[0].leader: needs a [connectivity]");
}

void bare_words_are_strings(void** /*state*/) {
  // `kind = persistent` without quotes: a string, so the loader reads the task kind.
  const auto load = load_with({parsed("task.kind=persistent"), parsed("task.decay_rate_per_s=-0.05")});
  assert_scenario_valid(load);
  assert_true(load.scenario->mission.task.kind == dfcov::ctrl::TaskKind::persistent);
}

void errors_name_the_override(void** /*state*/) {
  // A key the loader does not know: its usual message, with the override in front.
  auto load = load_with({parsed("task.required_coverag=3")});
  assert_scenario_error(load, kFile, 0, 0, "--set task.required_coverag=3: unknown key 'required_coverag'");
  // A wrong type and a value out of range: the loader's checks, no line in the file.
  load = load_with({parsed("time.duration_s=long")});
  assert_scenario_error(load, kFile, 0, 0, "--set time.duration_s=long: time.duration_s: expected a number");
  load = load_with({parsed("time.period_s=-1")});
  assert_true(!load.scenario.has_value());
  // Paths that cannot be placed.
  load = load_with({parsed("agents[2].leader=true")});
  assert_scenario_error(load, kFile, 0, 0, "agents has 2 entries");
  load = load_with({parsed("world[0].cell_m=1")});
  assert_scenario_error(load, kFile, 0, 0, "'world' is not an array to index");
  load = load_with({parsed("time.duration_s.x=1")});
  assert_scenario_error(load, kFile, 0, 0, "time.duration_s is a value, not a table");
  load = load_with({parsed("time..duration_s=1")});
  assert_scenario_error(load, kFile, 0, 0, "expected a key name");
  load = load_with({parsed("agents[x].leader=true")});
  assert_scenario_error(load, kFile, 0, 0, "an index is written [0]");
  load = load_with({parsed("time.duration_s=[1.0,")});
  assert_scenario_error(load, kFile, 0, 0, "the value is not TOML");
  // An untouched key's error keeps its line.
  load = load_with({parsed("world.cell_m=-1")});
  assert_true(!load.scenario.has_value());
}

void malformed_assignments_are_refused(void** /*state*/) {
  std::string error;
  assert_false(dfcov::sim::parse_override("time.duration_s", error).has_value());
  assert_true(error.find("expected KEY=VALUE") != std::string::npos);
  assert_false(dfcov::sim::parse_override("=3", error).has_value());
  assert_true(error.find("key before '=' is empty") != std::string::npos);
  assert_false(dfcov::sim::parse_override("a=", error).has_value());
  assert_true(error.find("no value") != std::string::npos);
  // The value may itself hold '='.
  const auto o = dfcov::sim::parse_override("description=\"a=b\"", error);
  assert_true(o.has_value() && o->key == "description" && o->value == "\"a=b\"");
}

void sweep_axes_split_only_at_top_level_commas(void** /*state*/) {
  std::string error;
  const auto axis = dfcov::sim::parse_sweep_axis("agents[0].start=[1.0, 2.0, 0.0], [3.0,4.0,0.0] ,\"x,y\"", error);
  assert_true(axis.has_value());
  assert_string_equal(axis->key.c_str(), "agents[0].start");
  assert_int_equal(axis->values.size(), 3);
  assert_string_equal(axis->values[0].c_str(), "[1.0, 2.0, 0.0]");
  assert_string_equal(axis->values[1].c_str(), "[3.0,4.0,0.0]");
  assert_string_equal(axis->values[2].c_str(), "\"x,y\"");
  assert_false(dfcov::sim::parse_sweep_axis("a=1,,2", error).has_value());
  assert_true(error.find("empty value") != std::string::npos);
  assert_false(dfcov::sim::parse_sweep_axis("a=[1,2", error).has_value());
  assert_true(error.find("unbalanced") != std::string::npos);
}

void combinations_vary_the_first_axis_slowest(void** /*state*/) {
  const std::vector<SweepAxis> axes = {{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}};
  const auto all = dfcov::sim::sweep_combinations(axes);
  assert_int_equal(all.size(), 6);
  const char* expected[6][2] = {{"1", "x"}, {"1", "y"}, {"1", "z"}, {"2", "x"}, {"2", "y"}, {"2", "z"}};
  for (std::size_t k = 0; k < 6; ++k) {
    assert_int_equal(all[k].size(), 2);
    assert_string_equal(all[k][0].key.c_str(), "a");
    assert_string_equal(all[k][0].value.c_str(), expected[k][0]);
    assert_string_equal(all[k][1].value.c_str(), expected[k][1]);
  }
}

void the_kept_text_reads_back_to_the_same_scenario(void** /*state*/) {
  const auto with = load_with({parsed("time.duration_s=3.25"), parsed("agents[0].adf.sigma_m=4.5")});
  assert_scenario_valid(with);
  const std::string& text = with.scenario->source_text;
  assert_true(text.rfind(std::string("# Written by dfsim: ") + kFile + " with --set time.duration_s=3.25", 0) == 0);
  const auto again = dfcov::sim::load_scenario_text(text, "again.toml");
  assert_scenario_valid(again);
  assert_true(again.scenario->duration_s == 3.25);
  assert_true(again.scenario->agents[0].config.adf.sigma_x_m == 4.5);
  assert_true(again.scenario->agents[1].config.adf.sigma_x_m == 3.0);
  assert_int_equal(again.scenario->agents.size(), 2);
  // Without overrides the kept text is the file itself, comments and all.
  const auto plain = load_with({});
  assert_scenario_valid(plain);
  std::ifstream in(kFile, std::ios::binary);
  std::ostringstream file;
  file << in.rdbuf();
  assert_true(file.str().size() > 100);
  assert_string_equal(plain.scenario->source_text.c_str(), file.str().c_str());
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(overrides_change_values_in_tables_and_arrays),
      cmocka_unit_test(an_override_may_add_an_optional_key_and_table),
      cmocka_unit_test(bare_words_are_strings),
      cmocka_unit_test(errors_name_the_override),
      cmocka_unit_test(malformed_assignments_are_refused),
      cmocka_unit_test(sweep_axes_split_only_at_top_level_commas),
      cmocka_unit_test(combinations_vary_the_first_axis_slowest),
      cmocka_unit_test(the_kept_text_reads_back_to_the_same_scenario),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
