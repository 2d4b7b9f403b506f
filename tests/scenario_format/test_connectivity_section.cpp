// [connectivity] and leader (docs/scenario-format.md): every key of ctrl::kConnectivityRealFields
// is read, checked against its row and reported at file:line:column; the rules that join the
// table with the team and the radio name the key to change. Line numbers are asserted exactly.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "dfcov/controller/connect/connectivity_params.hpp"
#include "scenario/round_timing.hpp"
#include "scenario/scenario.hpp"
#include "dfcov_test.hpp"
#include "scenario_test_support.hpp"

namespace {

using dfcov::sim::load_scenario_text;
using dfcov::sim::Scenario;
using dfcov::sim::ScenarioLoad;
namespace ctrl = dfcov::ctrl;

const char* const kInline = "inline.toml";

// Two agents 20 m apart; what a test appends starts at line 19.
const char* const kTwoAgents = R"(name = "conn"
[world]
origin_m = [0.0, 0.0]
size_m = [60.0, 40.0]
cell_m = 1.0
[time]
duration_s = 1.0
period_s = 0.05
[task]
kind = "uniform"
[[agents]]
id = 1
start = [10.0, 10.0, 0.0]
adf = { kind = "gaussian", amplitude = 1.0, sigma_m = 2.0 }
[[agents]]
id = 2
start = [30.0, 10.0, 0.0]
adf = { kind = "gaussian", amplitude = 1.0, sigma_m = 2.0 }
)";

ScenarioLoad load(const std::string& tail) { return load_scenario_text(std::string(kTwoAgents) + tail, kInline); }

// The column of the value in a line "key = value".
int value_column(const char* key) { return static_cast<int>(std::string(key).size()) + 4; }

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

void assert_same_params(const ctrl::ConnectivityParams& a, const ctrl::ConnectivityParams& b) {
  for (const ctrl::ConnectivityRealField& row : ctrl::kConnectivityRealFields) {
    if (a.*row.member != b.*row.member) fail_msg("%s: %g != %g", row.key, a.*row.member, b.*row.member);
  }
  assert_int_equal(a.enabled, b.enabled);
  assert_int_equal(a.rounds_per_period, b.rounds_per_period);
  assert_int_equal(a.team_size, b.team_size);
}

void every_key_of_the_table_is_read(void** /*state*/) {
  // A distinct valid value per row, written from the table itself: a row the loader does not
  // read would keep its default and fail below.
  std::string tail = "[connectivity]\nenabled = true\nrounds_per_period = 6\n";
  ctrl::ConnectivityParams expected;
  expected.enabled = true;
  expected.rounds_per_period = 6;
  expected.team_size = 2;
  int index = 0;
  for (const ctrl::ConnectivityRealField& row : ctrl::kConnectivityRealFields) {
    const bool bounded = row.max < ctrl::kConnectivityUnbounded;
    const double value = bounded ? row.min + (row.max - row.min) * 0.25 * (1 + index % 3) : row.min + 1.5 + index;
    assert_true(value != expected.*row.member);
    expected.*row.member = value;
    tail += std::string(row.key) + " = " + number(value) + "\n";
    ++index;
  }
  ctrl::ConnectivityParams rounded = expected;  // the text holds 6 digits
  for (const ctrl::ConnectivityRealField& row : ctrl::kConnectivityRealFields) {
    rounded.*row.member = std::stod(number(expected.*row.member));
  }
  const ScenarioLoad l = load(tail);
  assert_scenario_valid(l);
  const Scenario& s = *l.scenario;
  assert_true(s.connectivity.has_value());
  assert_same_params(*s.connectivity, rounded);
  for (const dfcov::sim::AgentSpec& agent : s.agents) {
    assert_same_params(agent.config.connectivity, rounded);
    assert_false(agent.config.connectivity.leader);
  }
}

void defaults_and_the_radio_range(void** /*state*/) {
  // Omitted keys keep the struct's defaults; team_size is the number of agents.
  ScenarioLoad l = load("[connectivity]\nenabled = true\n");
  assert_scenario_valid(l);
  ctrl::ConnectivityParams expected;
  expected.enabled = true;
  expected.team_size = 2;
  assert_same_params(*l.scenario->connectivity, expected);

  // Without range_m, R_com is the radio's.
  l = load("[comms]\nrange_m = 25.0\n[connectivity]\nenabled = true\n");
  assert_scenario_valid(l);
  assert_true(l.scenario->connectivity->range_m == 25.0);
  assert_true(l.scenario->agents[1].config.connectivity.range_m == 25.0);

  // `enabled` is off unless written; the table still defines the graph the truth measures.
  l = load("[connectivity]\nrange_m = 22.0\n");
  assert_scenario_valid(l);
  assert_false(l.scenario->connectivity->enabled);
  assert_false(l.scenario->agents[0].config.connectivity.enabled);
  assert_true(l.scenario->connectivity->range_m == 22.0);

  // No table: nothing is set, no agent runs the estimator.
  l = load("");
  assert_scenario_valid(l);
  assert_false(l.scenario->connectivity.has_value());
  assert_false(l.scenario->agents[0].config.connectivity.enabled);
}

void a_leader_is_the_agents_own_choice(void** /*state*/) {
  ScenarioLoad l = load("leader = true\n[connectivity]\nenabled = true\n");
  assert_scenario_valid(l);
  assert_false(l.scenario->agents[0].config.connectivity.leader);
  assert_true(l.scenario->agents[1].config.connectivity.leader);
  assert_true(l.scenario->agents[1].config.connectivity.enabled);
  assert_false(l.scenario->connectivity->leader);

  // Without [connectivity] there is nothing to lead.
  l = load("leader = true\n");
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 19, 10, "agents[1].leader: needs a [connectivity] table");

  l = load("leader = \"yes\"\n[connectivity]\n");
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 19, 10, "agents[1].leader: expected true or false, got a string");

  // Not in [defaults]: that would make the whole team leaders.
  l = load("[defaults]\nleader = true\n[connectivity]\n");
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 20, 1, "unknown key 'leader' in defaults");

  // The parameters are the team's: an agent cannot override them.
  l = load("connectivity = { k1 = 3.0 }\n[connectivity]\n");
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 19, 1,
                        "unknown key 'connectivity' in agents[1]: the connectivity parameters are the team's, in "
                        "[connectivity]; an agent only says leader = true");
}

void every_row_is_judged_against_its_bounds(void** /*state*/) {
  for (const ctrl::ConnectivityRealField& row : ctrl::kConnectivityRealFields) {
    // The bound itself when it is open, just below it when it is closed.
    const double bad = row.min_open ? row.min : row.min - 1.0;
    const std::string key = row.key;
    const int column = value_column(row.key);
    const ScenarioLoad l = load("[connectivity]\n" + key + " = " + number(bad) + "\n");
    assert_scenario_error_count(l, 1);
    const bool bounded = row.max < ctrl::kConnectivityUnbounded;
    const std::string rule = bounded ? "in " : row.min_open ? "> " : "≥ ";
    assert_scenario_error(l, kInline, 20, column, "connectivity." + key + ": must be " + rule);
    assert_scenario_error(l, kInline, 20, column, std::string(" (") + row.doc + "), got " + number(bad));
    if (bounded) {
      const ScenarioLoad high = load("[connectivity]\n" + key + " = " + number(row.max + 1.0) + "\n");
      assert_scenario_error_count(high, 1);
      assert_scenario_error(high, kInline, 20, column, "got " + number(row.max + 1.0));
    }
  }
  // Two rows word for word: the message is the table's.
  ScenarioLoad l = load("[connectivity]\nk1 = 0\n");
  assert_scenario_error(l, kInline, 20, 6, "connectivity.k1: must be > 0 (deflation gain of the λ2 estimator), got 0");
  l = load("[connectivity]\nfade_share = 1.5\n");
  assert_scenario_error(l, kInline, 20, 14,
                        "connectivity.fade_share: must be in [0, 0.99] (the weight fades smoothly to 0 between "
                        "fade_share·R_com and R_com), got 1.5");
  // The boundaries that are allowed.
  assert_scenario_valid(load("[connectivity]\nfade_share = 0\nbarrier_gain = 0\n"));
  assert_scenario_valid(load("[connectivity]\nfade_share = 0.99\n"));
}

void types_names_and_rounds(void** /*state*/) {
  ScenarioLoad l = load("[connectivity]\nk2 = \"4\"\n");
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 20, 6, "connectivity.k2: expected a number, got a string");

  l = load("[connectivity]\nk2 = nan\n");
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 20, 6, "connectivity.k2: must be a finite number");

  l = load("[connectivity]\nenabled = 1\n");
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 20, 11, "connectivity.enabled: expected true or false, got an integer");

  l = load("[connectivity]\nrounds_per_period = 2.0\n");
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 20, 21,
                        "connectivity.rounds_per_period: expected an integer, got a floating-point number");

  for (const char* bad : {"0", "33", "-1", "9999999999"}) {
    l = load("[connectivity]\nrounds_per_period = " + std::string(bad) + "\n");
    assert_scenario_error_count(l, 1);
    assert_scenario_error(l, kInline, 20, 21,
                          "connectivity.rounds_per_period: must be an integer in 1.." +
                              std::to_string(ctrl::kMaxConsensusRounds) + " (consensus rounds");
    assert_scenario_error(l, kInline, 20, 21, "got " + std::string(bad));
  }
  const std::string most = std::to_string(ctrl::kMaxConsensusRounds);
  assert_scenario_valid(load("[connectivity]\nrounds_per_period = " + most + "\n"));

  l = load("[connectivity]\nbarrier_gian = 3.0\nenabeld = true\n");
  assert_scenario_error_count(l, 2);
  assert_scenario_error(l, kInline, 20, 1, "unknown key 'barrier_gian' in connectivity (did you mean 'barrier_gain'?)");
  assert_scenario_error(l, kInline, 21, 1, "unknown key 'enabeld' in connectivity (did you mean 'enabled'?)");

  l = load_scenario_text(std::string("connectivity = 3\n") + kTwoAgents, kInline);
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 1, 16, "connectivity: expected a table, got an integer");
}

void the_estimator_gains_must_be_ordered(void** /*state*/) {
  // k1 ≥ k3: the written one of the pair is blamed (against the other's default), k3 when
  // both are.
  const ctrl::ConnectivityParams defaults;
  const std::string big_k1 = number(2.0 * defaults.k3);
  ScenarioLoad l = load("[connectivity]\nk1 = " + big_k1 + "\n");
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 20, 6, "connectivity.k1: must be < k3 (" + number(defaults.k3) + ")");
  assert_scenario_error(l, kInline, 20, 6, "got " + big_k1);

  l = load("[connectivity]\nk3 = " + number(0.5 * defaults.k1) + "\n");
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 20, 6, "connectivity.k3: must be > k1 (" + number(defaults.k1) + ")");

  l = load("[connectivity]\nk1 = 5\nk3 = 5\n");
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 21, 6, "connectivity.k3: must be > k1 (5): the normalisation gain has to "
                                           "outweigh the deflation, got 5");
  assert_scenario_valid(load("[connectivity]\nk1 = 5\nk3 = 5.5\n"));
}

void the_table_must_fit_the_team_and_the_radio(void** /*state*/) {
  // R_com beyond the radio's range: the estimator would count links no message crosses.
  ScenarioLoad l = load("[comms]\nrange_m = 20.0\n[connectivity]\nenabled = true\nrange_m = 25.0\n");
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 23, 11,
                        "connectivity.range_m: must be ≤ comms.range_m (20 m): the estimator would count links over "
                        "which no message travels, got 25");
  // Off, it only defines the graph the truth measures.
  assert_scenario_valid(load("[comms]\nrange_m = 20.0\n[connectivity]\nrange_m = 25.0\n"));
  assert_scenario_valid(load("[comms]\nrange_m = 20.0\n[connectivity]\nenabled = true\nrange_m = 20.0\n"));

  // A state older on arrival than message_timeout_s would never be used: period 0.05 s,
  // 8 rounds of 0.00625 s, a 0.2 s delay is 32 rounds, plus the next round: 0.20625 s.
  l = load("[comms]\ndelay_s = 0.2\n[connectivity]\nenabled = true\nmessage_timeout_s = 0.2\n");
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 23, 21,
                        "connectivity.message_timeout_s: must be ≥ 0.20625 s, the age of a neighbour's state when it "
                        "arrives (33 round(s) of period_s / rounds_per_period = 0.00625 s");
  assert_scenario_valid(load("[comms]\ndelay_s = 0.2\n[connectivity]\nenabled = true\nmessage_timeout_s = 0.20625\n"));
  // The default is named at the table when it is the one that does not fit.
  l = load("[comms]\ndelay_s = 0.6\n[connectivity]\nenabled = true\n");
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 21, 1, "connectivity.message_timeout_s: must be ≥ 0.60625 s");
  assert_scenario_error(l, kInline, 21, 1, "got 0.5 (the default)");

  // One agent has no graph to keep connected.
  const std::string one_agent = std::string(kTwoAgents).substr(0, std::string(kTwoAgents).find("[[agents]]\nid = 2"));
  l = load_scenario_text(one_agent + "[connectivity]\nenabled = true\n", kInline);
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 16, 11,
                        "connectivity.enabled: connectivity control needs at least 2 agents, the scenario has 1");
  assert_scenario_valid(load_scenario_text(one_agent + "[connectivity]\nenabled = false\n", kInline));

  // The estimator's messages use id 0 for no agent.
  const std::string zero = std::string(kTwoAgents).replace(std::string(kTwoAgents).find("id = 1"), 6, "id = 0");
  l = load_scenario_text(zero + "[connectivity]\nenabled = true\n", kInline);
  assert_scenario_error_count(l, 1);
  assert_scenario_error(l, kInline, 12, 6, "agents[0].id: must be ≥ 1 with connectivity control");
  assert_scenario_valid(load_scenario_text(zero + "[connectivity]\n", kInline));
}

void rounds_are_delivered_a_whole_number_of_rounds_late(void** /*state*/) {
  // The next round without delay; a delay of exactly k rounds adds k, anything more rounds up.
  assert_int_equal(dfcov::sim::round_timing(0.05, 4, 0.0).delivery_rounds, 1);
  assert_int_equal(dfcov::sim::round_timing(0.05, 4, 0.0125).delivery_rounds, 2);
  assert_int_equal(dfcov::sim::round_timing(0.05, 4, 0.0126).delivery_rounds, 3);
  assert_int_equal(dfcov::sim::round_timing(0.05, 4, 0.1).delivery_rounds, 9);
  assert_true(dfcov::sim::round_timing(0.05, 4, 0.1).age_on_arrival_s() == 9 * 0.0125);
}

void the_document_lists_every_key(void** /*state*/) {
  std::ifstream doc(DFCOV_SCENARIO_FORMAT_DOC);
  assert_true(doc.good());
  std::stringstream all;
  all << doc.rdbuf();
  const std::string text = all.str();
  const std::size_t begin = text.find("### `[connectivity]`");
  assert_true(begin != std::string::npos);
  const std::string section = text.substr(begin, text.find("\n### ", begin + 1) - begin);
  // Each row of the table is a line of the document's, with the struct's default in it.
  const ctrl::ConnectivityParams defaults;
  for (const ctrl::ConnectivityRealField& row : ctrl::kConnectivityRealFields) {
    const std::size_t at = section.find("| `" + std::string(row.key) + "` |");
    if (at == std::string::npos) fail_msg("%s is not documented", row.key);
    const std::string line = section.substr(at, section.find('\n', at) - at);
    const std::string value = "`" + number(defaults.*row.member) + "`";
    if (line.find(value) == std::string::npos) fail_msg("%s: the document's default is not %s", row.key, value.c_str());
  }
  for (const char* key : {"enabled", "rounds_per_period"}) {
    if (section.find("| `" + std::string(key) + "` |") == std::string::npos) fail_msg("%s is not documented", key);
  }
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(every_key_of_the_table_is_read),
      cmocka_unit_test(defaults_and_the_radio_range),
      cmocka_unit_test(a_leader_is_the_agents_own_choice),
      cmocka_unit_test(every_row_is_judged_against_its_bounds),
      cmocka_unit_test(types_names_and_rounds),
      cmocka_unit_test(the_estimator_gains_must_be_ordered),
      cmocka_unit_test(the_table_must_fit_the_team_and_the_radio),
      cmocka_unit_test(rounds_are_delivered_a_whole_number_of_rounds_late),
      cmocka_unit_test(the_document_lists_every_key),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
