// The true λ2 against hand computation: a path of three agents, whose Laplacian's eigenvalues
// are known in closed form, with the weights written out from docs/framework.md §12.1
// (a = exp(−ρ²/2σ_c²), times the smoothstep fade between fade_share·R_com and R_com).
#include <cmath>
#include <limits>
#include <vector>

#include "world/true_connectivity.hpp"
#include "dfcov_test.hpp"

namespace {

using dfcov::Vec2;
using dfcov::sim::ConnectivityTruth;
using dfcov::sim::true_connectivity;
namespace ctrl = dfcov::ctrl;

void path_of_three_matches_the_closed_form(void** /*state*/) {
  const ctrl::ConnectivityParams params;  // R_com 30 m, σ_c 15 m, fade from 24 m
  // 1–2: 10 m, before the fade; 2–3: 27 m, halfway through it; 1–3: 37 m, no link.
  const std::vector<Vec2> positions = {Vec2(0.0, 0.0), Vec2(10.0, 0.0), Vec2(37.0, 0.0)};
  const double sigma = 15.0;
  const double a = std::exp(-100.0 / (2 * sigma * sigma));
  const double s = (27.0 - 24.0) / 6.0;
  const double b = std::exp(-729.0 / (2 * sigma * sigma)) * (1.0 - 3 * s * s + 2 * s * s * s);
  // L = [[a, −a, 0], [−a, a + b, −b], [0, −b, b]]: eigenvalues 0 and a + b ± √(a² − ab + b²).
  const double lambda2 = a + b - std::sqrt(a * a - a * b + b * b);
  const ConnectivityTruth truth = true_connectivity(params, positions);
  assert_close(truth.lambda2, lambda2, 1e-12, 1e-12);
  assert_close(truth.min_distance_m, 10.0, 1e-12, 0.0);
  assert_close(truth.max_distance_m, 37.0, 1e-12, 0.0);
  // The order of the agents does not matter.
  const ConnectivityTruth shuffled = true_connectivity(params, {positions[2], positions[0], positions[1]});
  assert_close(shuffled.lambda2, lambda2, 1e-12, 1e-12);
}

void a_broken_graph_has_no_connectivity(void** /*state*/) {
  const ctrl::ConnectivityParams params;
  // 2–3 at R_com exactly: the weight is 0 there.
  const ConnectivityTruth truth = true_connectivity(params, {Vec2(0.0, 0.0), Vec2(10.0, 0.0), Vec2(40.0, 0.0)});
  assert_true(truth.lambda2 >= 0.0);
  assert_true(truth.lambda2 < 1e-12);
  // Two agents: λ2 = 2a.
  const ConnectivityTruth pair = true_connectivity(params, {Vec2(0.0, 0.0), Vec2(0.0, 12.0)});
  assert_close(pair.lambda2, 2.0 * std::exp(-144.0 / 450.0), 1e-12, 1e-12);
  // One agent has no second eigenvalue and no pair.
  const ConnectivityTruth one = true_connectivity(params, {Vec2(1.0, 1.0)});
  assert_true(std::isnan(one.lambda2));
  assert_true(std::isnan(one.min_distance_m));
  assert_true(std::isnan(one.max_distance_m));
}

void the_truth_uses_the_scenarios_graph(void** /*state*/) {
  dfcov::sim::Scenario s;
  s.agents.resize(3);
  // Unlimited radio and no table: no graph.
  assert_false(dfcov::sim::truth_connectivity_params(s).has_value());
  // A finite radio range: the default parameters with that R_com.
  s.comms.range_m = 18.0;
  std::optional<ctrl::ConnectivityParams> p = dfcov::sim::truth_connectivity_params(s);
  assert_true(p.has_value());
  assert_close(p->range_m, 18.0, 0.0, 0.0);
  assert_close(p->weight_sigma_m, ctrl::ConnectivityParams{}.weight_sigma_m, 0.0, 0.0);
  assert_int_equal(p->team_size, 3);
  // A [connectivity] table wins.
  ctrl::ConnectivityParams table;
  table.range_m = 12.0;
  s.connectivity = table;
  assert_close(dfcov::sim::truth_connectivity_params(s)->range_m, 12.0, 0.0, 0.0);
  // One agent: no graph whatever the file says.
  s.agents.resize(1);
  assert_false(dfcov::sim::truth_connectivity_params(s).has_value());
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(path_of_three_matches_the_closed_form),
      cmocka_unit_test(a_broken_graph_has_no_connectivity),
      cmocka_unit_test(the_truth_uses_the_scenarios_graph),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
