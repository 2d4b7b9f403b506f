// Connectivity in the in-process simulator: the estimators, fed over the simulated radio, settle
// on the true λ2 of a still team; the radio's range and a dead agent shape what each one can
// know, message by message; the outputs carry the truth and every estimate.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "report/run_outputs.hpp"
#include "sim_test_support.hpp"
#include "dfcov_test.hpp"

namespace {

namespace fs = std::filesystem;
using dfcov::sim::ConnectivityRow;
using dfcov::sim::RunLog;
using dfcov::sim::Scenario;

// After 60 s of a still team the estimates agree with the truth to 1e-8; 1 % leaves room for
// slower gains, not for a wrong graph.
constexpr double kSettled = 0.01;

Scenario still_team() { return dfcov::test::load_shipped("connectivity_static.toml"); }

// Every consensus round of the run: rounds_per_period per step, the last step included.
std::int64_t rounds_of(const Scenario& s, const RunLog& log) {
  return (log.steps + 1) * s.connectivity->rounds_per_period;
}

double weight_at(const Scenario& s, double distance_m) {
  const double sigma = s.connectivity->weight_sigma_m;
  return std::exp(-distance_m * distance_m / (2.0 * sigma * sigma));  // before the fade: < 24 m here
}

void estimates_settle_on_the_true_lambda2(void** /*state*/) {
  const Scenario s = still_team();
  const RunLog log = dfcov::test::run_or_die(s);
  assert_true(log.connectivity.size() >= 2);
  const ConnectivityRow& last = log.connectivity.back();
  const double truth = last.truth.lambda2;
  // Connected but far from complete: well inside the estimator's faithful range (< k1/k2).
  assert_true(truth > 0.1);
  assert_true(truth < 0.5 * s.connectivity->k1 / s.connectivity->k2);
  assert_int_equal(last.lambda2_estimates.size(), 5);
  for (std::size_t i = 0; i < last.lambda2_estimates.size(); ++i) {
    const double estimate = last.lambda2_estimates[i];
    if (!(std::fabs(estimate - truth) <= kSettled * truth)) {
      fail_msg("agent %u: estimate %.6g, true lambda2 %.6g", s.agents[i].config.id, estimate, truth);
    }
  }
  // Nobody moved (no coverage gain, no connectivity gain): the truth is one number throughout.
  assert_close(log.connectivity.front().truth.lambda2, truth, 1e-12, 0.0);
  assert_close(last.truth.min_distance_m, 18.0, 1e-9, 0.0);
  assert_close(last.truth.max_distance_m, std::hypot(40.0, 18.0), 1e-9, 0.0);
  // Every delivery reached its receiver: 5 senders × 4 receivers per round, all within 30 m
  // except the pairs beyond R_com, none lost.
  const std::int64_t rounds = rounds_of(s, log);
  assert_int_equal(log.messages_sent, 20 * rounds);
  assert_int_equal(log.messages_out_of_range, 4 * rounds);  // 1–3 and 1–5, both ways
  assert_int_equal(log.messages_lost, 0);
}

void messages_do_not_cross_the_radio_range(void** /*state*/) {
  // The radio (19 m) is shorter than the graph's R_com (30 m): only the 18 m links 2–4 and 3–5
  // carry messages, so each estimator sees its own component. The loader would refuse this
  // file; here it isolates the radio from the weights.
  Scenario s = still_team();
  s.comms.range_m = 19.0;
  const RunLog log = dfcov::test::run_or_die(s);
  const std::int64_t rounds = rounds_of(s, log);
  assert_int_equal(log.messages_sent, 20 * rounds);
  assert_int_equal(log.messages_out_of_range, 16 * rounds);
  const ConnectivityRow& last = log.connectivity.back();
  // The truth is the weights' graph, which the radio does not change.
  const RunLog reference = dfcov::test::run_or_die(still_team());
  assert_close(last.truth.lambda2, reference.connectivity.back().truth.lambda2, 1e-12, 0.0);
  // A pair's λ2 is 2a; the estimator reads it exactly at equilibrium.
  const double pair = 2.0 * weight_at(s, 18.0);
  for (const std::size_t i : {1u, 2u, 3u, 4u}) assert_close(last.lambda2_estimates[i], pair, 0.0, 1e-4);
  // Agent 1 hears nobody: an estimator without a single link reports 0, the truth of its
  // graph, not the k1/k2 its averages would settle on alone.
  assert_true(last.lambda2_estimates[0] == 0.0);
}

void a_dead_agent_neither_sends_nor_estimates(void** /*state*/) {
  Scenario s = still_team();
  s.faults.push_back({dfcov::sim::FaultKind::agent_stops, 5, 0.0});
  const RunLog log = dfcov::test::run_or_die(s);
  // Four live senders, three live receivers each, from the first round on.
  assert_int_equal(log.messages_sent, 12 * rounds_of(s, log));
  for (const ConnectivityRow& row : log.connectivity) assert_true(std::isnan(row.lambda2_estimates[4]));
  // The truth is the live team's: 1–2–3 in a row with 4 above 2, no longer any 5.
  const ConnectivityRow& last = log.connectivity.back();
  assert_close(last.truth.max_distance_m, 40.0, 1e-9, 0.0);
  for (std::size_t i = 0; i < 4; ++i) {
    if (!(std::fabs(last.lambda2_estimates[i] - last.truth.lambda2) <= kSettled * last.truth.lambda2)) {
      fail_msg("agent %zu: estimate %.6g, true lambda2 %.6g", i + 1, last.lambda2_estimates[i], last.truth.lambda2);
    }
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void outputs_carry_the_truth_and_every_estimate(void** /*state*/) {
  Scenario s = still_team();
  s.duration_s = 2.0;
  const RunLog log = dfcov::test::run_or_die(s);
  char pattern[] = "/tmp/dfcov-connectivity-XXXXXX";
  const char* dir = mkdtemp(pattern);
  assert_non_null(dir);
  const dfcov::sim::WrittenOutputs out = dfcov::sim::write_run_outputs(s, log, dir);
  if (!out.error.empty()) fail_msg("%s", out.error.c_str());
  const std::string csv = read_file(std::string(dir) + "/connectivity.csv");
  const std::string header =
      "t,lambda2_true,min_distance_m,max_distance_m,lambda2_estimate_1,lambda2_estimate_2,lambda2_estimate_3,"
      "lambda2_estimate_4,lambda2_estimate_5\n";
  assert_true(csv.rfind(header, 0) == 0);
  // One row per logged step: every 10th of 40 steps and the last.
  assert_int_equal(std::count(csv.begin(), csv.end(), '\n'), 1 + 5);
  for (const char* png : {"lambda2.png", "distances.png"}) {
    const std::string path = std::string(dir) + "/" + png;
    if (!fs::exists(path) || fs::file_size(path) < 1000) fail_msg("missing %s", png);
  }
  const std::string summary = read_file(std::string(dir) + "/summary.json");
  assert_non_null(std::strstr(summary.c_str(), "\"connectivity\": {"));
  assert_non_null(std::strstr(summary.c_str(), "\"disconnected\": false"));
  assert_non_null(std::strstr(summary.c_str(), "\"min_lambda2_true\""));
  fs::remove_all(dir);

  // A run with no graph says so.
  Scenario alone = still_team();
  alone.duration_s = 0.5;
  alone.connectivity.reset();
  alone.comms.range_m = 0.0;
  for (dfcov::sim::AgentSpec& a : alone.agents) a.config.connectivity = {};
  const RunLog none = dfcov::test::run_or_die(alone);
  assert_true(none.connectivity.empty());
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(estimates_settle_on_the_true_lambda2),
      cmocka_unit_test(messages_do_not_cross_the_radio_range),
      cmocka_unit_test(a_dead_agent_neither_sends_nor_estimates),
      cmocka_unit_test(outputs_carry_the_truth_and_every_estimate),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
