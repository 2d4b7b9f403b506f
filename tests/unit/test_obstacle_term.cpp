// Obstacle avoidance (thesis Ch. 3, decide/obstacle_term.hpp): the barrier l_o against its
// formula, zero from R_o on, +inf at and inside r_o; the gradient of Σ_k l_o(‖q − o_k‖) against
// central finite differences (each point counts once: no factor 2 as between agents), its
// closed form and direction for one point, and the finite floor push inside r_o.
//
// Tolerances as in test_collision_term.cpp: h = 1e-5·(ρ_min − r_o), so the truncation error is
// ≈ 1e-10 of the gradient and the rounding ≈ ε·Σl/h.
#include <cmath>
#include <limits>

#include "dfcov/controller/decide/obstacle_term.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Span;
using dfcov::Status;
using dfcov::Vec2;
using dfcov::ctrl::obstacle_barrier;
using dfcov::ctrl::obstacle_term;
using dfcov::ctrl::ObstacleRadii;
using dfcov::ctrl::ObstacleTerm;
using dfcov::test::Rng;

constexpr int kMaxPoints = 12;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The thesis' form written from the spec, independently of the library.
double spec_barrier(const ObstacleRadii& radii, double x) {
  const double ratio = (x * x - radii.detection_m * radii.detection_m) /
                       (x * x - radii.safety_m * radii.safety_m);
  const double m = std::fmin(0.0, ratio);
  return m * m;
}

double potential(const ObstacleRadii& radii, const Vec2& q, const Vec2* points, int n) {
  double v = 0.0;
  for (int k = 0; k < n; ++k) v += obstacle_barrier(radii, (q - points[k]).norm());
  return v;
}

ObstacleRadii radii_case(int k) {
  switch (k) {
    case 0: return ObstacleRadii{0.5, 1.0};
    case 1: return ObstacleRadii{0.2, 2.5};
    default: return ObstacleRadii{1.0, 1.1};
  }
}

void barrier_matches_its_formula_between_the_radii(void** /*state*/) {
  Rng rng(5);
  for (int k = 0; k < 3; ++k) {
    const ObstacleRadii radii = radii_case(k);
    for (int i = 0; i < 2000; ++i) {
      const double rho = rng.uniform(radii.safety_m * 1.0001, 2.0 * radii.detection_m);
      assert_close(obstacle_barrier(radii, rho), spec_barrier(radii, rho), 1e-300, 1e-12);
    }
  }
  // A hand value: r_o = 0.5, R_o = 1, ρ = 0.75: ((0.5625 − 1)/(0.5625 − 0.25))² = 1.96.
  assert_close(obstacle_barrier(ObstacleRadii{0.5, 1.0}, 0.75), 1.96, 0.0, 1e-14);
}

void barrier_is_zero_from_detection_on_and_infinite_inside_safety(void** /*state*/) {
  for (int k = 0; k < 3; ++k) {
    const ObstacleRadii radii = radii_case(k);
    const double r = radii.safety_m;
    const double big_r = radii.detection_m;
    assert_true(obstacle_barrier(radii, big_r) == 0.0);
    assert_true(obstacle_barrier(radii, big_r * 1.01) == 0.0);
    assert_true(obstacle_barrier(radii, 1e9) == 0.0);
    assert_true(obstacle_barrier(radii, big_r * (1.0 - 1e-9)) < 1e-15);  // continuous at R_o
    double previous = kInf;
    for (int i = 1; i < 1000; ++i) {
      const double l = obstacle_barrier(radii, r + (big_r - r) * i / 1000.0);
      assert_true(l < previous && l > 0.0);
      previous = l;
    }
    assert_true(obstacle_barrier(radii, r * (1.0 + 1e-7)) > 1e12);
    // The formula would give 0 (or a small value) here; a collided state must never be cheap.
    for (double rho : {r, 0.999 * r, 0.5 * r, 0.0}) assert_true(obstacle_barrier(radii, rho) == kInf);
  }
}

void gradient_matches_finite_differences(void** /*state*/) {
  Rng rng(17);
  int pushing = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const ObstacleRadii radii = radii_case(trial % 3);
    const double r = radii.safety_m;
    const double big_r = radii.detection_m;
    const int n = rng.integer(1, kMaxPoints);
    const Vec2 q(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
    Vec2 points[kMaxPoints];
    double closest = kInf;
    for (int k = 0; k < n; ++k) {
      const double rho = rng.chance(0.8) ? rng.uniform(r * 1.001, big_r) : rng.uniform(big_r, 2.0 * big_r);
      const double dir = rng.angle();
      points[k] = q + rho * Vec2(std::cos(dir), std::sin(dir));
      closest = std::fmin(closest, rho);
    }
    const ObstacleTerm term = obstacle_term(radii, q, Span<const Vec2>(points, static_cast<std::size_t>(n)));
    const double v = potential(radii, q, points, n);
    assert_close(term.value, v, 0.0, 1e-12);
    assert_close(term.nearest_m, closest, 0.0, 1e-12);
    const double h = 1e-5 * (closest - r);
    const Vec2 fd = dfcov::test::position_gradient_fd(
        [&](const Vec2& p) { return potential(radii, p, points, n); }, q, h);
    assert_vec_close(term.gradient, fd, 1e-9 + 50.0 * std::numeric_limits<double>::epsilon() * v / h, 1e-6);
    if (closest < big_r) {
      ++pushing;
    } else {
      assert_true(term.gradient.isZero(0.0));
      assert_true(term.value == 0.0);
    }
  }
  assert_true(pushing > 2000);
}

// One point inside R_o: the gradient points at it (so −γ_o∇ pushes away) with the closed-form
// size 4(R² − r²)(R² − ρ²)ρ/(ρ² − r²)³, half of what a neighbour agent at the same distance
// gives (2.12); beyond R_o nothing.
void gradient_direction_and_size_for_one_point(void** /*state*/) {
  const ObstacleRadii radii{0.5, 1.0};
  Rng rng(23);
  for (int i = 0; i < 1000; ++i) {
    const Vec2 own(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
    const double dir = rng.angle();
    const Vec2 u(std::cos(dir), std::sin(dir));
    const double rho = rng.uniform(0.5001, 0.9999);
    const Vec2 point = own + rho * u;
    const Vec2 g = obstacle_term(radii, own, Span<const Vec2>(&point, 1)).gradient;
    assert_true(g.dot(u) > 0.0);
    assert_close(std::fabs(g.x() * u.y() - g.y() * u.x()), 0.0, 1e-12 * g.norm(), 0.0);
    const double rho2 = rho * rho;
    const double expected = 4.0 * (1.0 - 0.25) * (1.0 - rho2) / std::pow(rho2 - 0.25, 3) * rho;
    assert_close(g.norm(), expected, 1e-12, 1e-9);
    const Vec2 far = own + rng.uniform(1.0, 10.0) * u;
    const ObstacleTerm none = obstacle_term(radii, own, Span<const Vec2>(&far, 1));
    assert_true(none.gradient.isZero(0.0) && none.value == 0.0);
  }
  const ObstacleTerm empty = obstacle_term(radii, Vec2(1.0, 2.0), Span<const Vec2>());
  assert_true(empty.gradient.isZero(0.0) && empty.value == 0.0 && empty.nearest_m == kInf);
}

// At or inside r_o the value is +inf and the push is the floor push (the gradient at
// 1.000001·r_o), finite and away, however deep; a point exactly at the agent gives no push.
void inside_safety_the_push_is_the_finite_floor_push(void** /*state*/) {
  const ObstacleRadii radii{0.5, 1.0};
  const Vec2 own(0.0, 0.0);
  const Vec2 at_floor(0.5 * 1.000001, 0.0);
  const double floor_push = obstacle_term(radii, own, Span<const Vec2>(&at_floor, 1)).gradient.norm();
  assert_true(std::isfinite(floor_push) && floor_push > 1e6);
  for (double rho : {0.5, 0.4, 0.1, 1e-6}) {
    const Vec2 point(rho, 0.0);
    const ObstacleTerm term = obstacle_term(radii, own, Span<const Vec2>(&point, 1));
    assert_true(term.value == kInf);
    assert_true(term.gradient.x() > 0.0 && term.gradient.y() == 0.0);
    assert_close(term.gradient.norm(), floor_push, 0.0, 1e-5);
  }
  const ObstacleTerm same = obstacle_term(radii, own, Span<const Vec2>(&own, 1));
  assert_true(same.gradient.isZero(0.0) && same.value == kInf && same.nearest_m == 0.0);
}

void validate_rejects_bad_radii(void** /*state*/) {
  assert_status(dfcov::ctrl::validate(ObstacleRadii{0.5, 1.0}), Status::ok);
  assert_status(dfcov::ctrl::validate(ObstacleRadii{0.5, 0.5}), Status::invalid_argument);
  assert_status(dfcov::ctrl::validate(ObstacleRadii{0.5, 0.3}), Status::invalid_argument);
  assert_status(dfcov::ctrl::validate(ObstacleRadii{0.0, 1.0}), Status::invalid_argument);
  assert_status(dfcov::ctrl::validate(ObstacleRadii{-1.0, 1.0}), Status::invalid_argument);
  assert_status(dfcov::ctrl::validate(ObstacleRadii{std::nan(""), 1.0}), Status::not_finite);
  assert_status(dfcov::ctrl::validate(ObstacleRadii{0.5, kInf}), Status::not_finite);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(barrier_matches_its_formula_between_the_radii),
      cmocka_unit_test(barrier_is_zero_from_detection_on_and_infinite_inside_safety),
      cmocka_unit_test(gradient_matches_finite_differences),
      cmocka_unit_test(gradient_direction_and_size_for_one_point),
      cmocka_unit_test(inside_safety_the_push_is_the_finite_floor_push),
      cmocka_unit_test(validate_rejects_bad_radii),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
