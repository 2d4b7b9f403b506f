// Connectivity preservation (docs/framework.md §12): the link weight and its slope, the
// barrier's slope, the decentralised λ2 estimator against an eigen-decomposition of the true
// Laplacian on static teams, its pose gradient against finite differences of the true λ2, bad
// messages, and the term inside a tick.
//
// The estimator runs here as it runs in the simulator: R rounds per period, each round using
// the neighbours' states of the round before (one round of delay).
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "dfcov/controller/agent_controller.hpp"
#include "dfcov/controller/connect/connectivity_term.hpp"
#include "dfcov/controller/connect/lambda2_estimator.hpp"
#include "dfcov/controller/connect/link_weight.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Status;
using dfcov::Vec2;
using dfcov::ctrl::ConnectivityMessage;
using dfcov::ctrl::ConnectivityParams;
using dfcov::ctrl::Lambda2Estimator;
using dfcov::ctrl::link_weight;
using dfcov::test::Rng;

constexpr int kMaxTeam = 8;
using Matrix = Eigen::Matrix<double, kMaxTeam, kMaxTeam>;

ConnectivityParams params_for(int team_size) {
  ConnectivityParams p;
  p.enabled = true;
  p.team_size = static_cast<std::uint16_t>(team_size);
  return p;
}

// λ2 of the weighted Laplacian, from Eigen's symmetric eigen-solver (unused rows and columns
// are isolated nodes, whose zero eigenvalues are skipped by taking the (k − n + 1)-th).
double true_lambda2(const ConnectivityParams& p, const Vec2* q, int n) {
  Matrix laplacian = Matrix::Zero();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const double a = link_weight(p, (q[i] - q[j]).norm()).value;
      laplacian(i, j) = -a;
      laplacian(i, i) += a;
    }
  }
  for (int i = n; i < kMaxTeam; ++i) laplacian(i, i) = 1e6;  // out of the way, above every real one
  Eigen::SelfAdjointEigenSolver<Matrix> solver(laplacian, Eigen::EigenvaluesOnly);
  return solver.eigenvalues()(1);
}

struct Team {
  int n = 0;
  Vec2 q[kMaxTeam];
  Lambda2Estimator estimator[kMaxTeam];
};

// Runs `seconds` of rounds from start_s at `rounds` per 0.05 s period, each round on the previous
// round's messages.
void run_rounds(Team& team, double seconds, int rounds, double start_s = 0.0) {
  const double dt = 0.05 / rounds;
  const int total = static_cast<int>(std::lround(seconds / dt));
  ConnectivityMessage sent[kMaxTeam];
  for (int k = 0; k < total; ++k) {
    const double t = start_s + k * dt;
    for (int i = 0; i < team.n; ++i) sent[i] = team.estimator[i].message(t, team.q[i]);
    for (int i = 0; i < team.n; ++i) {
      for (int j = 0; j < team.n; ++j) {
        if (j != i) assert_int_equal(static_cast<int>(team.estimator[i].receive(sent[j])), 0);
      }
      assert_int_equal(static_cast<int>(team.estimator[i].round(t + dt, team.q[i], dt)), 0);
    }
  }
}

// A random team whose graph is connected with λ2 in [0.15, 0.9·k1/k2): agents dropped one by one
// within reach of an earlier one. (Weaker graphs settle too, but from a cold start they may
// take minutes: docs/framework.md §12.2.)
bool random_team(Rng& rng, Team& team, const ConnectivityParams& p) {
  team.q[0] = Vec2(0.0, 0.0);
  for (int i = 1; i < team.n; ++i) {
    const int anchor = rng.integer(0, i - 1);
    const double rho = rng.uniform(5.0, 0.95 * p.range_m);
    const double dir = rng.angle();
    team.q[i] = team.q[anchor] + rho * Vec2(std::cos(dir), std::sin(dir));
    for (int j = 0; j < i; ++j) {
      if ((team.q[i] - team.q[j]).norm() < 3.0) return false;
    }
  }
  const double l2 = true_lambda2(p, team.q, team.n);
  return l2 > 0.15 && l2 < 0.9 * p.k1 / p.k2;
}

void link_weight_is_gaussian_then_fades_smoothly_to_zero(void** /*state*/) {
  const ConnectivityParams p = params_for(5);
  const double fade_from = p.fade_share * p.range_m;
  for (double rho = 0.0; rho <= fade_from; rho += 0.37) {
    assert_close(link_weight(p, rho).value, std::exp(-rho * rho / (2.0 * p.weight_sigma_m * p.weight_sigma_m)),
                 0.0, 1e-15);
  }
  assert_true(link_weight(p, p.range_m).value == 0.0);
  assert_true(link_weight(p, p.range_m * 2.0).value == 0.0);
  assert_true(link_weight(p, std::numeric_limits<double>::quiet_NaN()).value == 0.0);
  // C¹ at both ends of the fade: value and slope agree from either side.
  const double e = 1e-7;
  // (A jump in the value would show as 1e-3 or more; a jump in the slope as 1e-2 or more.)
  assert_close(link_weight(p, fade_from - e).value, link_weight(p, fade_from + e).value, 1e-8, 0.0);
  assert_close(link_weight(p, fade_from - e).slope_per_m, link_weight(p, fade_from + e).slope_per_m, 1e-7, 0.0);
  assert_close(link_weight(p, p.range_m - e).value, 0.0, 1e-12, 0.0);
  assert_close(link_weight(p, p.range_m - e).slope_per_m, 0.0, 1e-7, 0.0);
  // The slope against central differences everywhere inside R, and never positive.
  Rng rng(3);
  for (int i = 0; i < 2000; ++i) {
    const double rho = rng.uniform(0.01, p.range_m - 0.01);
    const double h = 1e-6;
    const double fd = (link_weight(p, rho + h).value - link_weight(p, rho - h).value) / (2.0 * h);
    assert_close(link_weight(p, rho).slope_per_m, fd, 1e-9, 1e-6);
    assert_true(link_weight(p, rho).slope_per_m <= 0.0);
  }
}

void barrier_slope_is_the_derivative_of_coth_with_a_floor(void** /*state*/) {
  ConnectivityParams p = params_for(5);
  for (double l = p.barrier_epsilon + p.barrier_floor + 0.01; l < 3.0; l += 0.05) {
    const double h = 1e-6;
    const auto coth = [&](double x) { return 1.0 / std::tanh(x - p.barrier_epsilon); };
    assert_close(dfcov::ctrl::connectivity_barrier_slope(p, l), (coth(l + h) - coth(l - h)) / (2.0 * h), 1e-6, 1e-6);
  }
  // Below ε + floor, and for a NaN estimate, the slope is the floor's: steepest, finite.
  const double floor_slope = -1.0 / std::pow(std::sinh(p.barrier_floor), 2);
  assert_close(dfcov::ctrl::connectivity_barrier_slope(p, p.barrier_epsilon), floor_slope, 0.0, 1e-12);
  assert_close(dfcov::ctrl::connectivity_barrier_slope(p, -5.0), floor_slope, 0.0, 1e-12);
  assert_close(dfcov::ctrl::connectivity_barrier_slope(p, std::numeric_limits<double>::quiet_NaN()), floor_slope, 0.0,
               1e-12);
  // The term pulls up the λ2 gradient (V' < 0), scaled by k_c.
  const Vec2 g = dfcov::ctrl::connectivity_gradient(p, 0.5, Vec2(1.0, -2.0));
  assert_true(g.x() < 0.0 && g.y() > 0.0);
  p.barrier_gain = 0.0;
  assert_true(dfcov::ctrl::connectivity_gradient(p, 0.5, Vec2(1.0, -2.0)).isZero(0.0));
}

void estimates_settle_within_one_percent_of_the_true_lambda2(void** /*state*/) {
  Rng rng(17);
  int teams = 0;
  double worst = 0.0;
  while (teams < 12) {
    static Team team;  // large: out of the stack
    team = Team{};
    team.n = 3 + teams % (kMaxTeam - 2);
    const ConnectivityParams p = params_for(team.n);
    if (!random_team(rng, team, p)) continue;
    for (int i = 0; i < team.n; ++i) {
      assert_int_equal(static_cast<int>(team.estimator[i].configure(p, static_cast<std::uint16_t>(10 + i))), 0);
    }
    run_rounds(team, 60.0, p.rounds_per_period);
    const double truth = true_lambda2(p, team.q, team.n);
    for (int i = 0; i < team.n; ++i) {
      const double error = std::fabs(team.estimator[i].lambda2() - truth) / truth;
      worst = std::fmax(worst, error);
      if (error > 0.1) {
        std::printf("team %d (n = %d): agent %d estimates %.4f, true λ2 %.4f\n", teams, team.n, i,
                    team.estimator[i].lambda2(), truth);
      }
      assert_true(error <= 0.01);  // the issue asks 10 %; they settle far closer, so a slip shows
    }
    ++teams;
  }
  std::printf("worst relative λ̂2 error over 12 teams after 60 s: %.4f\n", worst);
}

// Five agents (the shipped teams' size) that stay gathered: beyond k1/k2 the estimate reads
// k1/k2, below it the truth. This holds at 16 rounds a period; at the default 8 the exchange of
// held values oscillates in such a team (−1.8 to 7.2 within 3 m; docs/framework.md §12.2, "A
// gathered team"), so a team that stays this close must run 16.
void a_gathered_team_of_five_reads_k1_over_k2_at_16_rounds(void** /*state*/) {
  constexpr int kTeam = 5;
  constexpr int kRounds = 16;
  for (const double spacing_m : {1.5, 3.0, 6.0}) {
    static Team team;
    team = Team{};
    team.n = kTeam;
    const ConnectivityParams p = params_for(kTeam);
    for (int i = 0; i < kTeam; ++i) {
      team.q[i] = Vec2(spacing_m * (i % 3), spacing_m * (i / 3));
      assert_int_equal(static_cast<int>(team.estimator[i].configure(p, static_cast<std::uint16_t>(1 + i))), 0);
    }
    const double truth = true_lambda2(p, team.q, kTeam);
    const double expected = std::fmin(truth, p.k1 / p.k2);
    run_rounds(team, 40.0, kRounds);
    double lowest = INFINITY;
    double highest = -INFINITY;
    for (int look = 0; look < 40; ++look) {  // every 0.5 s for 20 s: a swing shows between looks
      run_rounds(team, 0.5, kRounds, 40.0 + 0.5 * look);
      for (int i = 0; i < kTeam; ++i) {
        lowest = std::fmin(lowest, team.estimator[i].lambda2());
        highest = std::fmax(highest, team.estimator[i].lambda2());
      }
    }
    std::printf("five agents %.1f m apart: true λ2 %.3f, estimates %.4f .. %.4f\n", spacing_m, truth, lowest, highest);
    assert_true(truth > 0.95 * p.k1 / p.k2);  // every spacing is beyond or at the faithful range's end
    assert_true(std::fabs(lowest - expected) < 0.01 && std::fabs(highest - expected) < 0.01);  // measured 0.004
  }
}

void gradient_matches_finite_differences_of_the_true_lambda2(void** /*state*/) {
  Rng rng(29);
  int teams = 0;
  while (teams < 6) {
    static Team team;
    team = Team{};
    team.n = 4 + teams % 4;
    const ConnectivityParams p = params_for(team.n);
    if (!random_team(rng, team, p)) continue;
    for (int i = 0; i < team.n; ++i) (void)team.estimator[i].configure(p, static_cast<std::uint16_t>(1 + i));
    run_rounds(team, 120.0, p.rounds_per_period);
    // One more exchange so every estimator holds its neighbours' final states.
    for (int i = 0; i < team.n; ++i) {
      for (int j = 0; j < team.n; ++j) {
        if (j != i) (void)team.estimator[i].receive(team.estimator[j].message(200.0, team.q[j]));
      }
    }
    for (int i = 0; i < team.n; ++i) {
      const Vec2 estimated = team.estimator[i].lambda2_gradient(200.0, team.q[i]);
      const Vec2 fd = dfcov::test::position_gradient_fd(
          [&](const Vec2& moved) {
            Vec2 q[kMaxTeam];
            for (int j = 0; j < team.n; ++j) q[j] = team.q[j];
            q[i] = moved;
            return true_lambda2(p, q, team.n);
          },
          team.q[i], 1e-4);
      // The estimate carries the estimator's few-per-cent error on v2 (squared) and on N·Ave(x²).
      assert_vec_close(estimated, fd, 0.02 * fd.norm() + 1e-6, 0.0);
    }
    ++teams;
  }
}

void bad_messages_are_refused_and_lose_nothing(void** /*state*/) {
  const ConnectivityParams p = params_for(4);
  Lambda2Estimator e;
  assert_int_equal(static_cast<int>(e.receive(ConnectivityMessage{})), static_cast<int>(Status::not_configured));
  assert_int_equal(static_cast<int>(e.configure(p, 0)), static_cast<int>(Status::invalid_argument));
  assert_int_equal(static_cast<int>(e.configure(p, 7)), 0);
  ConnectivityMessage good{3, 1.0, 10.0, 0.0, {}};
  good.state.x = 0.5;
  assert_int_equal(static_cast<int>(e.receive(good)), 0);
  ConnectivityMessage bad = good;
  bad.state.z_square = std::numeric_limits<double>::quiet_NaN();
  bad.time_s = 2.0;
  assert_int_equal(static_cast<int>(e.receive(bad)), static_cast<int>(Status::not_finite));
  bad = good;
  bad.source_id = 7;
  assert_int_equal(static_cast<int>(e.receive(bad)), static_cast<int>(Status::invalid_argument));
  bad.source_id = 0;
  assert_int_equal(static_cast<int>(e.receive(bad)), static_cast<int>(Status::invalid_argument));
  // An older message of a known source changes nothing.
  ConnectivityMessage older = good;
  older.time_s = 0.5;
  older.state.x = -3.0;
  assert_int_equal(static_cast<int>(e.receive(older)), 0);
  assert_int_equal(static_cast<int>(e.round(1.0, Vec2(0.0, 0.0), 0.0125)), 0);
  assert_int_equal(e.links(), 1);
  // The kept state is the good one: the gradient pulls towards it with (x_i − 0.5)².
  const Vec2 g = e.lambda2_gradient(1.0, Vec2(0.0, 0.0));
  assert_true(g.x() > 0.0);
  // Stale after message_timeout_s: no link.
  assert_int_equal(static_cast<int>(e.round(1.0 + 2.0 * p.message_timeout_s, Vec2(0.0, 0.0), 0.0125)), 0);
  assert_int_equal(e.links(), 0);
  // Bad round arguments.
  assert_int_equal(static_cast<int>(e.round(NAN, Vec2(0.0, 0.0), 0.0125)), static_cast<int>(Status::not_finite));
  assert_int_equal(static_cast<int>(e.round(1.0, Vec2(0.0, 0.0), 0.0)), static_cast<int>(Status::invalid_argument));
}

void a_full_table_takes_a_new_source_only_in_place_of_a_stale_one(void** /*state*/) {
  const ConnectivityParams p = params_for(40);
  Lambda2Estimator e;
  assert_int_equal(static_cast<int>(e.configure(p, 1)), 0);
  for (std::uint16_t id = 2; id < 2 + dfcov::ctrl::kMaxNeighbours; ++id) {
    assert_int_equal(static_cast<int>(e.receive(ConnectivityMessage{id, 1.0 + id * 1e-3, 1.0, 1.0, {}})), 0);
  }
  const auto extra = static_cast<std::uint16_t>(2 + dfcov::ctrl::kMaxNeighbours);
  assert_int_equal(static_cast<int>(e.receive(ConnectivityMessage{extra, 1.1, 1.0, 1.0, {}})),
                   static_cast<int>(Status::capacity_exceeded));
  assert_int_equal(static_cast<int>(e.receive(ConnectivityMessage{extra, 1.0 + 2.0 * p.message_timeout_s, 1.0, 1.0, {}})),
                   0);
}

void validation_reads_the_table(void** /*state*/) {
  ConnectivityParams p = params_for(5);
  assert_int_equal(static_cast<int>(validate(p)), 0);
  for (const auto& field : dfcov::ctrl::kConnectivityRealFields) {
    ConnectivityParams bad = p;
    bad.*field.member = std::numeric_limits<double>::quiet_NaN();
    assert_int_equal(static_cast<int>(validate(bad)), static_cast<int>(Status::not_finite));
    bad.*field.member = field.min - 1.0;
    assert_int_equal(static_cast<int>(validate(bad)), static_cast<int>(Status::invalid_argument));
    assert_true(dfcov::ctrl::find_connectivity_field(field.key) == &field);
  }
  assert_true(dfcov::ctrl::find_connectivity_field("no_such_key") == nullptr);
  p.k1 = p.k3;
  assert_int_equal(static_cast<int>(validate(p)), static_cast<int>(Status::invalid_argument));
  p = params_for(1);
  assert_int_equal(static_cast<int>(validate(p)), static_cast<int>(Status::invalid_argument));
  p = params_for(5);
  p.rounds_per_period = 0;
  assert_int_equal(static_cast<int>(validate(p)), static_cast<int>(Status::invalid_argument));
}

// Two agents 25 m apart, coverage gain 0: after 20 s of rounds the follower's tick pulls it
// towards the other agent by exactly k_c·V'(λ̂2)·∂λ̂2/∂p, and the leader's adds nothing.
void the_tick_adds_the_term_for_followers_only(void** /*state*/) {
  using namespace dfcov::ctrl;
  static AgentController agents[2];
  const dfcov::GridSpec grid{0.0, 0.0, 0.5, 80, 80};
  const dfcov::Pose poses[2] = {{5.0, 20.0, 0.0}, {30.0, 20.0, 0.0}};
  for (int i = 0; i < 2; ++i) {
    AgentConfig c;
    c.id = static_cast<std::uint16_t>(i + 1);
    c.adf.kind = AdfKind::gaussian;
    c.adf.amplitude = 3.0;
    c.adf.sigma_x_m = c.adf.sigma_y_m = 3.0;
    c.limits = Limits{1.0, 1.0};
    c.radii = CollisionRadii{0.5, 1.0};
    c.gains.coverage = 0.0;
    c.connectivity = params_for(2);
    c.connectivity.leader = i == 1;
    assert_int_equal(static_cast<int>(agents[i].configure(c, grid)), 0);
    Mission m;
    m.task.kind = TaskKind::uniform;
    m.task.uniform_level = 1.0;
    assert_int_equal(static_cast<int>(agents[i].set_mission(m)), 0);
  }
  const int rounds = agents[0].config().connectivity.rounds_per_period;
  double t = 0.0;
  for (int k = 0; k < 400 * rounds; ++k) {
    t += 0.05 / rounds;
    const ConnectivityMessage m0 = agents[0].connectivity_message();
    const ConnectivityMessage m1 = agents[1].connectivity_message();
    if (k > 0) {
      assert_int_equal(static_cast<int>(agents[0].receive_connectivity(m1)), 0);
      assert_int_equal(static_cast<int>(agents[1].receive_connectivity(m0)), 0);
    }
    assert_int_equal(static_cast<int>(agents[0].connectivity_round(t, poses[0])), 0);
    assert_int_equal(static_cast<int>(agents[1].connectivity_round(t, poses[1])), 0);
  }
  const ConnectivityParams& p = agents[0].config().connectivity;
  const LinkWeight w = link_weight(p, 25.0);
  const double truth = 2.0 * w.value;  // two nodes: λ2 = 2·a
  TickReport report[2];
  for (int i = 0; i < 2; ++i) {
    NeighbourState other;
    other.id = static_cast<std::uint16_t>(2 - i);
    other.adf.params = agents[1 - i].config().adf;
    other.adf.pose = poses[1 - i];
    other.limits = agents[1 - i].config().limits;
    TickInput in;
    in.time_s = t;
    in.pose = poses[i];
    in.neighbours = dfcov::Span<const NeighbourState>(&other, 1);
    assert_int_equal(static_cast<int>(agents[i].tick(in, report[i])), 0);
    assert_close(report[i].lambda2_estimate, truth, 0.0, 0.01);
    assert_int_equal(report[i].connectivity_links, 1);
  }
  // v2 = ±(1, −1)/√2, so (v2_1 − v2_2)² = 2 and ∂λ2/∂p_1 = 2·a'(ρ)·(p_1 − p_2)/ρ.
  const Vec2 expected = p.barrier_gain * connectivity_barrier_slope(p, report[0].lambda2_estimate) * 2.0 *
                        w.slope_per_m * Vec2(-1.0, 0.0);
  assert_vec_close(report[0].connectivity_gradient, expected, 0.0, 0.03);
  assert_true(report[0].command.velocity_mps.x() > 0.0);  // towards the other agent
  assert_true(report[1].connectivity_gradient.isZero(0.0));
  assert_true(report[1].command.velocity_mps.isZero(0.0));  // a leader with nothing to cover stays
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(link_weight_is_gaussian_then_fades_smoothly_to_zero),
      cmocka_unit_test(barrier_slope_is_the_derivative_of_coth_with_a_floor),
      cmocka_unit_test(estimates_settle_within_one_percent_of_the_true_lambda2),
      cmocka_unit_test(gradient_matches_finite_differences_of_the_true_lambda2),
      cmocka_unit_test(a_gathered_team_of_five_reads_k1_over_k2_at_16_rounds),
      cmocka_unit_test(bad_messages_are_refused_and_lose_nothing),
      cmocka_unit_test(a_full_table_takes_a_new_source_only_in_place_of_a_stale_one),
      cmocka_unit_test(validation_reads_the_table),
      cmocka_unit_test(the_tick_adds_the_term_for_followers_only),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
