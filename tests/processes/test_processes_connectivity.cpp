// (e) Connectivity in process mode: four dfagents hold still in an uneven chain
// (scenarios/connectivity_static.toml: no coverage gain, no connectivity pull, 10 s) while
// their λ2 estimators run over DDS, four consensus rounds per period, the world pacing rounds
// 1–3 of every step (docs/processes.md, "Connectivity"). The truth is computed here, with
// Eigen, from the agents' true final poses (agents.csv) and ctrl::link_weight: λ2 of the
// weighted Laplacian of the static graph.
//
// Asserted: every agent's λ̂2 (summary.json, and connectivity.csv from 8 s on) within 1 % of the
// truth (the estimator, run by hand with these gains on this graph, is within 1e-4 by 7 s);
// every agent ran exactly R rounds per period (its exit line); the world heard every round's
// state of every agent and missed none of its round waits; at most a fifth of the neighbours'
// states came a round late; nobody moved or died.
#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "dfcov/controller/connect/link_weight.hpp"
#include "process_test_support.hpp"
#include "dfcov_test.hpp"  // last

namespace {

constexpr std::int64_t kRounds = 4;          // the scenario's rounds_per_period
constexpr double kRelativeTolerance = 0.01;  // |λ̂2 − λ2| ≤ 1 % of λ2
constexpr double kSettled_s = 8.0;           // from here on every logged estimate is within it
constexpr double kStill_m = 1e-6;            // no gain moves them: the plant holds them exactly
// A neighbour's state travels to an agent on another path than the world's clock that follows
// it, so a few arrive after that clock and are combined a round late (measured 3–4 % under
// user-mode Linux); the world's barrier keeps it a few: without it most would be.
constexpr double kLateShareMax = 0.2;
const std::vector<std::string> kIds = {"1", "2", "3", "4"};

struct Agent {
  double x_m = 0.0;
  double y_m = 0.0;
};

double true_lambda2(const std::vector<Agent>& agents) {
  dfcov::ctrl::ConnectivityParams params;  // the scenario changes no parameter of the weights
  const auto n = static_cast<Eigen::Index>(agents.size());
  Eigen::MatrixXd laplacian = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      if (i == j) continue;
      const double rho = std::hypot(agents[static_cast<std::size_t>(i)].x_m - agents[static_cast<std::size_t>(j)].x_m,
                                    agents[static_cast<std::size_t>(i)].y_m - agents[static_cast<std::size_t>(j)].y_m);
      const double a = dfcov::ctrl::link_weight(params, rho).value;
      laplacian(i, j) -= a;
      laplacian(i, i) += a;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(laplacian);
  return solver.eigenvalues()(1);
}

// "name=<number>" from an agent's exit line.
long long counter_in_log(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    if (line.find(" end: ") != std::string::npos) last = line;
  }
  const std::size_t at = last.find(" " + name + "=");
  return at == std::string::npos ? -1 : std::stoll(last.substr(at + name.size() + 2));
}

bool within(double estimate, double truth) { return std::fabs(estimate - truth) <= kRelativeTolerance * truth; }

void estimates_over_dds_reach_the_true_lambda2(void** /*state*/) {
  const std::string dir = dfcov::test::fresh_out_dir("connectivity");
  assert_int_equal(dfcov::test::run_dfsim(dfcov::test::scenario_path("connectivity_static.toml"), dir, "processes"), 0);
  const nlohmann::json s = dfcov::test::read_summary(dir);
  assert_true(s.is_object());
  const long steps = s["steps"].get<long>();
  std::printf("wall %.1f s for %ld steps (real-time factor %.3f)\n", s["wall_time_s"].get<double>(), steps,
              s["real_time_factor"].get<double>());

  // The true final poses, and that they are the start poses.
  const auto rows = dfcov::test::read_csv(dir + "/agents.csv");
  std::vector<Agent> final_poses(kIds.size());
  std::vector<Agent> first_poses(kIds.size());
  std::vector<bool> seen(kIds.size(), false);
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < kIds.size(); ++i) {
      if (row.at("id") != kIds[i]) continue;
      const Agent p{dfcov::test::number(row, "x"), dfcov::test::number(row, "y")};
      if (!seen[i]) first_poses[i] = p;
      seen[i] = true;
      final_poses[i] = p;
    }
  }
  for (std::size_t i = 0; i < kIds.size(); ++i) {
    assert_true(seen[i]);
    assert_true(std::hypot(final_poses[i].x_m - first_poses[i].x_m, final_poses[i].y_m - first_poses[i].y_m) < kStill_m);
  }
  const double truth = true_lambda2(final_poses);
  std::printf("true lambda2 %.6f\n", truth);
  assert_true(truth > 0.1);  // connected, and not trivially

  for (const std::string& id : kIds) {
    const nlohmann::json& a = s["processes"]["agents"][id];
    assert_false(a["dead"].get<bool>());
    assert_int_equal(a["steps_done"].get<long>(), steps);
    const nlohmann::json& c = a["connectivity"];
    assert_true(c["lambda2_estimate"].is_number());
    const double estimate = c["lambda2_estimate"].get<double>();
    const long long rounds_run = counter_in_log(dir + "/agents/agent_" + id + ".log", "consensus_rounds");
    const long long errors = counter_in_log(dir + "/agents/agent_" + id + ".log", "consensus_round_errors");
    const long long late = counter_in_log(dir + "/agents/agent_" + id + ".log", "consensus_states_late");
    std::printf("agent %s: lambda2 estimate %.6f (error %.2e), states heard %lld, rounds missed %lld, rounds run %lld, "
                "neighbour states late %lld\n",
                id.c_str(), estimate, estimate - truth, c["states_heard"].get<long long>(),
                c["rounds_missed"].get<long long>(), rounds_run, late);
    assert_true(within(estimate, truth));
    // Exactly R rounds per period, each state heard (round 0's with the tick, the others waited for).
    assert_int_equal(rounds_run, kRounds * steps);
    assert_int_equal(errors, 0);
    assert_int_equal(c["rounds_missed"].get<long long>(), 0);
    assert_true(c["states_heard"].get<long long>() >= (kRounds - 1) * steps);
    assert_true(c["states_heard"].get<long long>() <= kRounds * steps);
    const auto neighbour_states = static_cast<double>((kIds.size() - 1) * static_cast<std::size_t>(kRounds * steps));
    assert_true(late >= 0);
    assert_true(static_cast<double>(late) <= kLateShareMax * neighbour_states);
  }

  // The time series the recorder wrote from them: settled from kSettled_s on.
  const auto series = dfcov::test::read_csv(dir + "/connectivity.csv");
  std::size_t settled_rows = 0;
  for (const auto& row : series) {
    if (dfcov::test::number(row, "t") < kSettled_s - 1e-9) continue;
    ++settled_rows;
    for (const std::string& id : kIds) {
      const double estimate = dfcov::test::number(row, ("lambda2_estimate_" + id).c_str());
      if (!within(estimate, truth)) std::printf("t=%s agent %s: %.6f\n", row.at("t").c_str(), id.c_str(), estimate);
      assert_true(within(estimate, truth));
    }
  }
  assert_true(settled_rows >= 2);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(estimates_over_dds_reach_the_true_lambda2)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
