// Collision avoidance (docs/framework.md §6, thesis (2.9)–(2.13)): the barrier l(ρ) against its
// formula, collision_gradient against central finite differences of the team potential
// v = Σ_i Σ_{j≠i} l(‖q_i − q_j‖) (every pair counted twice, so ∂v/∂q_i = 2 Σ_j ∂l(ρ_ij)/∂q_i),
// zero beyond R, growth towards r, the floor inside r, and validation.
//
// Tolerances. The barrier is smooth on (r, R) but steep near r: its k-th derivative scales like
// l/(ρ − r)^k. The finite-difference step is h = 1e-5·(ρ_min − r) for the closest neighbour, so
// the truncation error (h²/6)·v''' is ≈ 1e-10 of the gradient and the rounding ≈ ε·v/h; we
// allow 1e-6·‖∂v/∂q‖ + 1e-9 + 50·ε·v/h per component.
#include <cmath>
#include <limits>

#include "dfcov/controller/decide/collision_term.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::kPi;
using dfcov::Span;
using dfcov::Status;
using dfcov::Vec2;
using dfcov::ctrl::collision_barrier;
using dfcov::ctrl::collision_gradient;
using dfcov::ctrl::CollisionRadii;
using dfcov::test::Rng;

constexpr int kMaxAgents = 8;

// (2.9) written from the spec, independently of the library: (min(0, (x² − R²)/(x² − r²)))².
double spec_barrier(const CollisionRadii& radii, double x) {
  const double ratio = (x * x - radii.detection_m * radii.detection_m) /
                       (x * x - radii.safety_m * radii.safety_m);
  const double m = std::fmin(0.0, ratio);
  return m * m;
}

// v of (2.10) over a whole team, every ordered pair (i, j ≠ i).
double team_potential(const CollisionRadii& radii, const Vec2* q, int n) {
  double v = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (j != i) v += collision_barrier(radii, (q[i] - q[j]).norm());
    }
  }
  return v;
}

// Radii of the thesis' effective-coverage experiment and two other shapes.
CollisionRadii radii_case(int k) {
  switch (k) {
    case 0: return CollisionRadii{0.5, 1.0};
    case 1: return CollisionRadii{0.3, 2.0};
    default: return CollisionRadii{1.0, 1.2};
  }
}

void barrier_matches_its_formula(void** /*state*/) {
  Rng rng(11);
  for (int k = 0; k < 3; ++k) {
    const CollisionRadii radii = radii_case(k);
    for (int i = 0; i < 2000; ++i) {
      const double rho = rng.uniform(radii.safety_m * 1.0001, 2.0 * radii.detection_m);
      assert_close(collision_barrier(radii, rho), spec_barrier(radii, rho), 1e-300, 1e-12);
    }
  }
}

void barrier_is_zero_beyond_detection_and_grows_towards_safety(void** /*state*/) {
  for (int k = 0; k < 3; ++k) {
    const CollisionRadii radii = radii_case(k);
    const double r = radii.safety_m;
    const double big_r = radii.detection_m;
    assert_true(collision_barrier(radii, big_r) == 0.0);
    assert_true(collision_barrier(radii, big_r * 1.5) == 0.0);
    assert_true(collision_barrier(radii, 1e6) == 0.0);
    // Continuous at R: l ~ ((R² − ρ²)/(R² − r²))² → 0.
    assert_true(collision_barrier(radii, big_r * (1.0 - 1e-9)) < 1e-15);
    // Strictly decreasing on (r, R) and unbounded as ρ → r⁺.
    double previous = INFINITY;
    for (int i = 1; i < 1000; ++i) {
      const double rho = r + (big_r - r) * i / 1000.0;
      const double l = collision_barrier(radii, rho);
      assert_true(l < previous);
      assert_true(l > 0.0);
      previous = l;
    }
    assert_true(collision_barrier(radii, r * (1.0 + 1e-6)) > 1e10);
  }
}

void gradient_matches_finite_differences_of_team_potential(void** /*state*/) {
  Rng rng(21);
  int checked = 0;
  int pushing = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const CollisionRadii radii = radii_case(trial % 3);
    const double r = radii.safety_m;
    const double big_r = radii.detection_m;
    const int n = rng.integer(2, kMaxAgents);
    Vec2 q[kMaxAgents];
    // Agent 0 at a random place; the others at distances in (r, 1.5 R) from it, some beyond R;
    // every pair must stay above r (the barrier's domain), so draw until it does.
    q[0] = Vec2(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
    bool ok = true;
    for (int j = 1; j < n && ok; ++j) {
      bool placed = false;
      for (int attempt = 0; attempt < 50 && !placed; ++attempt) {
        const double rho = rng.chance(0.8) ? rng.uniform(r * 1.001, big_r) : rng.uniform(big_r, 1.5 * big_r);
        const double dir = rng.angle();
        q[j] = q[0] + rho * Vec2(std::cos(dir), std::sin(dir));
        placed = true;
        // Neighbours keep 1.1·r between themselves: their own pairs are constants of v, and a
        // huge constant would only add rounding to the finite difference.
        for (int k = 1; k < j; ++k) placed &= (q[j] - q[k]).norm() > 1.1 * r;
      }
      ok = placed;
    }
    if (!ok) continue;
    ++checked;
    double closest = INFINITY;
    for (int j = 1; j < n; ++j) closest = std::fmin(closest, (q[j] - q[0]).norm());

    const Vec2 g = collision_gradient(radii, q[0], Span<const Vec2>(q + 1, static_cast<std::size_t>(n - 1)));
    const double h = 1e-5 * (closest - r);
    const Vec2 fd = dfcov::test::position_gradient_fd(
        [&](const Vec2& p) {
          Vec2 moved[kMaxAgents];
          for (int j = 0; j < n; ++j) moved[j] = q[j];
          moved[0] = p;
          return team_potential(radii, moved, n);
        },
        q[0], h);
    const double v = team_potential(radii, q, n);
    assert_vec_close(g, fd, 1e-9 + 50.0 * std::numeric_limits<double>::epsilon() * v / h, 1e-6);
    if (closest < big_r) ++pushing;
    else assert_true(g.isZero(0.0));
  }
  assert_true(checked > 2500);
  assert_true(pushing > 1000);  // most configurations really exercised the barrier
}

// One neighbour inside R: the gradient points at it (so −γ∇v pushes away), its size is the
// closed form of (2.12), and it vanishes once the neighbour is at or beyond R.
void gradient_direction_and_reach(void** /*state*/) {
  const CollisionRadii radii{0.5, 1.0};
  Rng rng(31);
  for (int i = 0; i < 1000; ++i) {
    const Vec2 own(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
    const double dir = rng.angle();
    const Vec2 u(std::cos(dir), std::sin(dir));
    const double rho = rng.uniform(0.5001, 0.9999);
    const Vec2 other = own + rho * u;
    const Vec2 g = collision_gradient(radii, own, Span<const Vec2>(&other, 1));
    assert_true(g.dot(u) > 0.0);
    assert_close(std::fabs(g.x() * u.y() - g.y() * u.x()), 0.0, 1e-12 * g.norm(), 0.0);  // parallel
    const double r2 = 0.25;
    const double big_r2 = 1.0;
    const double rho2 = rho * rho;
    const double expected = 2.0 * 4.0 * (big_r2 - r2) * (big_r2 - rho2) / std::pow(rho2 - r2, 3) * rho;
    assert_close(g.norm(), expected, 1e-12, 1e-9);

    const Vec2 far = own + rng.uniform(1.0, 10.0) * u;
    assert_true(collision_gradient(radii, own, Span<const Vec2>(&far, 1)).isZero(0.0));
  }
  // No neighbours: no push.
  assert_true(collision_gradient(radii, Vec2(1.0, 2.0), Span<const Vec2>()).isZero(0.0));
}

// At or inside r (only through sensing error) the push must stay finite and away from the
// neighbour; a coincident neighbour gives no direction and is skipped.
void gradient_inside_safety_radius_is_finite_and_repulsive(void** /*state*/) {
  const CollisionRadii radii{0.5, 1.0};
  const Vec2 own(0.0, 0.0);
  for (double rho : {0.5, 0.4, 0.1, 1e-6}) {
    const Vec2 other(rho, 0.0);
    const Vec2 g = collision_gradient(radii, own, Span<const Vec2>(&other, 1));
    assert_true(dfcov::is_finite(g));
    assert_true(g.x() > 0.0);
    assert_true(g.y() == 0.0);
  }
  const Vec2 same = own;
  assert_true(collision_gradient(radii, own, Span<const Vec2>(&same, 1)).isZero(0.0));
}

// collision_term.hpp promises that a neighbour at or inside r "pushes with the value the barrier
// has at 1.000001·r": the same push however deep the intrusion. (At 8f79913 the push shrank in
// proportion to ρ, vanishing as the neighbour got closer; this test caught it.)
void gradient_inside_safety_radius_equals_the_floor_push(void** /*state*/) {
  const CollisionRadii radii{0.5, 1.0};
  const Vec2 own(0.0, 0.0);
  const Vec2 at_floor(0.5 * 1.000001, 0.0);
  const double floor_push = collision_gradient(radii, own, Span<const Vec2>(&at_floor, 1)).norm();
  for (double rho : {0.5, 0.4, 0.1, 1e-6}) {
    const Vec2 other(rho, 0.0);
    const double push = collision_gradient(radii, own, Span<const Vec2>(&other, 1)).norm();
    assert_close(push, floor_push, 0.0, 1e-5);
  }
}

void validate_rejects_bad_radii(void** /*state*/) {
  assert_status(dfcov::ctrl::validate(CollisionRadii{0.5, 1.0}), Status::ok);
  assert_status(dfcov::ctrl::validate(CollisionRadii{0.5, 0.5}), Status::invalid_argument);
  assert_status(dfcov::ctrl::validate(CollisionRadii{0.5, 0.4}), Status::invalid_argument);
  assert_status(dfcov::ctrl::validate(CollisionRadii{0.0, 1.0}), Status::invalid_argument);
  assert_status(dfcov::ctrl::validate(CollisionRadii{-0.5, 1.0}), Status::invalid_argument);
  assert_status(dfcov::ctrl::validate(CollisionRadii{std::nan(""), 1.0}), Status::not_finite);
  assert_status(dfcov::ctrl::validate(CollisionRadii{0.5, INFINITY}), Status::not_finite);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(barrier_matches_its_formula),
      cmocka_unit_test(barrier_is_zero_beyond_detection_and_grows_towards_safety),
      cmocka_unit_test(gradient_matches_finite_differences_of_team_potential),
      cmocka_unit_test(gradient_direction_and_reach),
      cmocka_unit_test(gradient_inside_safety_radius_is_finite_and_repulsive),
      cmocka_unit_test(gradient_inside_safety_radius_equals_the_floor_push),
      cmocka_unit_test(validate_rejects_bad_radii),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
