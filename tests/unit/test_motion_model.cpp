// The motion model (motion_model.hpp): where a command held for one period takes the agent.
// The controller's descent check predicts with it and the in-process simulator's ideal plant is
// the same model, so it must be the exact solution: a straight line for a single integrator,
// the circular arc for a unicycle, against an independent closed form written here in the
// cancellation-free chord form chord = v·T·sinc(ωT/2) at heading θ + ωT/2.
//
// Tolerances: 1e-12 m + 1e-12·|step| where the library's formula is well conditioned; just
// above its straight-line threshold (|ωT| ≥ 1e-9) the library's R·(sin(θ + ωT) − sin θ) form
// loses about ε/|ωT| of relative precision (observed ≈ 3e-7 of the step at ωT = 1e-9), so
// there the allowance is 1e-6·|step| — physically nothing (1e-8 m on a 5 cm step), noted in
// the report rather than treated as a bug.
#include <cmath>

#include "dfcov/controller/decide/motion_model.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::kPi;
using dfcov::Pose;
using dfcov::Vec2;
using dfcov::ctrl::Command;
using dfcov::ctrl::DynamicsKind;
using dfcov::ctrl::predict_pose;
using dfcov::test::Rng;

Vec2 exact_unicycle_position(const Pose& p, double v, double w, double t) {
  const double half = 0.5 * w * t;
  const double sinc = half == 0.0 ? 1.0 : std::sin(half) / half;
  const double chord = v * t * sinc;
  return Vec2(p.x_m + chord * std::cos(p.theta_rad + half), p.y_m + chord * std::sin(p.theta_rad + half));
}

void single_integrator_moves_in_a_straight_line(void** /*state*/) {
  Rng rng(1);
  for (int i = 0; i < 5000; ++i) {
    const Pose p = rng.pose(-50.0, 50.0);
    Command c;
    c.dynamics = DynamicsKind::single_integrator;
    c.velocity_mps = Vec2(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
    c.turn_radps = rng.uniform(-10.0, 10.0);
    const double t = rng.uniform(0.001, 1.0);
    const Pose n = predict_pose(p, c, t);
    assert_close(n.x_m, p.x_m + c.velocity_mps.x() * t, 1e-12, 1e-15);
    assert_close(n.y_m, p.y_m + c.velocity_mps.y() * t, 1e-12, 1e-15);
    assert_close(std::cos(n.theta_rad), std::cos(p.theta_rad + c.turn_radps * t), 1e-12, 0.0);
    assert_close(std::sin(n.theta_rad), std::sin(p.theta_rad + c.turn_radps * t), 1e-12, 0.0);
  }
}

void unicycle_follows_the_exact_arc(void** /*state*/) {
  Rng rng(2);
  for (int i = 0; i < 20000; ++i) {
    const Pose p = rng.pose(-50.0, 50.0);
    Command c;
    c.dynamics = DynamicsKind::unicycle;
    c.forward_mps = rng.uniform(-3.0, 3.0);
    // Turn rates from straight (0, 1e-13) through gentle to several turns per period.
    const double magnitude = rng.chance(0.05) ? 0.0 : std::pow(10.0, rng.uniform(-12.0, 2.0));
    c.turn_radps = rng.chance(0.5) ? magnitude : -magnitude;
    const double t = rng.uniform(0.001, 1.0);
    const Pose n = predict_pose(p, c, t);
    const Vec2 expected = exact_unicycle_position(p, c.forward_mps, c.turn_radps, t);
    const double step_m = std::fabs(c.forward_mps) * t;
    const double turn = std::fabs(c.turn_radps * t);
    const double rel = (turn >= 1e-9 && turn < 1e-3) ? 1e-6 : 1e-12;
    const double tol = 1e-12 + rel * step_m;
    if (!((n.position() - expected).norm() <= tol)) {
      print_error("v %.6g w %.6g t %.6g: predicted (%.17g, %.17g), exact (%.17g, %.17g)\n", c.forward_mps,
                  c.turn_radps, t, n.x_m, n.y_m, expected.x(), expected.y());
      fail();
    }
    // The heading advances by ωT and is kept in (−π, π].
    assert_true(n.theta_rad > -kPi - 1e-12 && n.theta_rad <= kPi + 1e-12);
    assert_close(std::cos(n.theta_rad), std::cos(p.theta_rad + c.turn_radps * t), 1e-9, 0.0);
    assert_close(std::sin(n.theta_rad), std::sin(p.theta_rad + c.turn_radps * t), 1e-9, 0.0);
  }
}

// A full turn (ωT = 2π) brings the unicycle back where it started; half a turn puts it 2v/ω
// to the side of its start, perpendicular to the initial heading.
void unicycle_arc_geometry(void** /*state*/) {
  Command c;
  c.dynamics = DynamicsKind::unicycle;
  c.forward_mps = 1.0;
  c.turn_radps = 2.0 * kPi;
  const Pose start{3.0, -2.0, 0.4};
  const Pose full = predict_pose(start, c, 1.0);
  assert_close(full.x_m, start.x_m, 1e-12, 0.0);
  assert_close(full.y_m, start.y_m, 1e-12, 0.0);
  const Pose half = predict_pose(start, c, 0.5);
  const double diameter = 2.0 * 1.0 / (2.0 * kPi);
  const Vec2 left(-std::sin(start.theta_rad), std::cos(start.theta_rad));
  assert_vec_close(half.position(), Vec2(start.position() + diameter * left), 1e-12, 0.0);
  // Stopped: nothing moves.
  const Pose still = predict_pose(start, Command::stop(DynamicsKind::unicycle), 0.05);
  assert_true(still.x_m == start.x_m && still.y_m == start.y_m);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(single_integrator_moves_in_a_straight_line),
      cmocka_unit_test(unicycle_follows_the_exact_arc),
      cmocka_unit_test(unicycle_arc_geometry),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
