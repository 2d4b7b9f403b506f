// From pose gradient to command (docs/framework.md §5, thesis (2.11), (2.14)) and input
// saturation: single integrator u = −G; unicycle direct [v, ω] = −gᵀG, which is a descent
// direction (ṗ·G = −|gᵀG|² ≤ 0); look-ahead steering makes the look-ahead point move at −G_xy;
// saturation scales the whole command by one factor, so its direction is kept.
//
// Tolerances: the mappings are a few products and sums, so results are compared at 1e-12
// relative (a few hundred ulps); the look-ahead velocity measured from an exactly integrated
// unicycle over dt = 1e-6 s differs from the instantaneous one by O(dt·|ω|·|v|), so that check
// allows 1e-5 relative.
#include <algorithm>
#include <cmath>

#include "dfcov/controller/decide/input_mapping.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Pose;
using dfcov::Status;
using dfcov::Vec2;
using dfcov::Vec3;
using dfcov::ctrl::Command;
using dfcov::ctrl::DynamicsKind;
using dfcov::ctrl::Limits;
using dfcov::ctrl::map_gradient_to_command;
using dfcov::ctrl::saturate;
using dfcov::ctrl::Steering;
using dfcov::test::Rng;

Vec3 random_gradient(Rng& rng) {
  const double scale = std::pow(10.0, rng.uniform(-3.0, 3.0));
  return scale * Vec3(rng.normal(), rng.normal(), rng.normal());
}

// Displacement of the look-ahead point p̃ = q + l[cos θ, sin θ] of a unicycle moving exactly
// under constant (v, ω) for dt, written without cancellation: the position moves along the
// chord 2(v/ω) sin(ωdt/2) at heading θ + ωdt/2, and [cos, sin] changes by
// 2 sin(ωdt/2)[−sin, cos](θ + ωdt/2).
Vec2 look_ahead_displacement(const Pose& p, double v, double w, double dt, double l) {
  const double half = 0.5 * w * dt;
  const double sinc = half == 0.0 ? 1.0 : std::sin(half) / half;
  const double mid = p.theta_rad + half;
  const Vec2 along(std::cos(mid), std::sin(mid));
  const Vec2 left(-along.y(), along.x());
  return v * dt * sinc * along + l * w * dt * sinc * left;
}

void single_integrator_follows_minus_gradient(void** /*state*/) {
  Rng rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Pose pose = rng.pose(-20.0, 20.0);
    const Vec3 g = random_gradient(rng);
    for (Steering s : {Steering::automatic, Steering::direct, Steering::look_ahead}) {
      const Command c = map_gradient_to_command(DynamicsKind::single_integrator, s, 0.5, pose, g);
      assert_true(c.dynamics == DynamicsKind::single_integrator);
      // Negation is exact.
      assert_true(c.velocity_mps.x() == -g.x() && c.velocity_mps.y() == -g.y());
      assert_true(c.turn_radps == -g.z());
      assert_true(c.forward_mps == 0.0);
      assert_close(c.linear_speed_mps(), g.head<2>().norm(), 0.0, 1e-15);
    }
  }
}

void unicycle_direct_is_minus_g_transpose_gradient_and_descends(void** /*state*/) {
  Rng rng(2);
  for (int i = 0; i < 1000; ++i) {
    const Pose pose = rng.pose(-20.0, 20.0);
    const Vec3 g = random_gradient(rng);
    const Command c = map_gradient_to_command(DynamicsKind::unicycle, Steering::direct, 0.5, pose, g);
    assert_true(c.dynamics == DynamicsKind::unicycle);
    const double ct = std::cos(pose.theta_rad);
    const double st = std::sin(pose.theta_rad);
    // gᵀ = [[cos θ, sin θ, 0], [0, 0, 1]].
    const double v = -(ct * g.x() + st * g.y());
    const double w = -g.z();
    assert_close(c.forward_mps, v, 1e-12 * g.norm(), 1e-12);
    assert_true(c.turn_radps == w);
    // ṗ = g u, and ṗ·G = −|gᵀG|² ≤ 0: the step descends whatever the pose.
    const Vec3 pose_rate(c.forward_mps * ct, c.forward_mps * st, c.turn_radps);
    const double rate = pose_rate.dot(g);
    const double expected = -(c.forward_mps * c.forward_mps + c.turn_radps * c.turn_radps);
    assert_close(rate, expected, 1e-12 * g.squaredNorm(), 1e-12);
    assert_true(rate <= 1e-12 * g.squaredNorm());
  }
}

// p̃ = q + l[cos θ, sin θ] moves at ṗ̃ = [v cos θ − l ω sin θ, v sin θ + l ω cos θ]; look-ahead
// steering must make that equal −G_xy.
void look_ahead_point_moves_at_minus_gradient(void** /*state*/) {
  Rng rng(3);
  for (int i = 0; i < 1000; ++i) {
    const Pose pose = rng.pose(-20.0, 20.0);
    const Vec3 g = random_gradient(rng);
    const double l = rng.uniform(0.05, 2.0);
    const Command c = map_gradient_to_command(DynamicsKind::unicycle, Steering::look_ahead, l, pose, g);
    const double ct = std::cos(pose.theta_rad);
    const double st = std::sin(pose.theta_rad);
    const Vec2 rate(c.forward_mps * ct - l * c.turn_radps * st, c.forward_mps * st + l * c.turn_radps * ct);
    assert_vec_close(rate, Vec2(-g.head<2>()), 1e-300, 1e-12);
    // The same, measured on an exactly integrated unicycle over a short interval.
    const double dt = 1e-6 / std::max(1.0, std::fabs(c.turn_radps));
    const Vec2 moved = look_ahead_displacement(pose, c.forward_mps, c.turn_radps, dt, l) / dt;
    assert_vec_close(moved, Vec2(-g.head<2>()), 1e-300, 1e-5);
  }
}

// Automatic steering is resolved by the controller; here it must behave as direct.
void automatic_steering_maps_like_direct(void** /*state*/) {
  Rng rng(4);
  for (int i = 0; i < 200; ++i) {
    const Pose pose = rng.pose(-20.0, 20.0);
    const Vec3 g = random_gradient(rng);
    const Command a = map_gradient_to_command(DynamicsKind::unicycle, Steering::automatic, 0.5, pose, g);
    const Command d = map_gradient_to_command(DynamicsKind::unicycle, Steering::direct, 0.5, pose, g);
    assert_true(a.forward_mps == d.forward_mps && a.turn_radps == d.turn_radps);
  }
}

void saturation_keeps_direction_and_respects_both_limits(void** /*state*/) {
  Rng rng(5);
  int limited = 0;
  for (int i = 0; i < 5000; ++i) {
    const Limits limits{rng.uniform(0.1, 3.0), rng.uniform(0.1, 5.0)};
    Command c;
    c.dynamics = rng.chance(0.5) ? DynamicsKind::single_integrator : DynamicsKind::unicycle;
    const double scale = std::pow(10.0, rng.uniform(-2.0, 3.0));
    if (c.dynamics == DynamicsKind::single_integrator) {
      c.velocity_mps = scale * Vec2(rng.normal(), rng.normal());
    } else {
      c.forward_mps = scale * rng.normal();
    }
    c.turn_radps = scale * rng.normal();
    const Command original = c;
    const double factor = saturate(limits, c);
    assert_true(factor > 0.0 && factor <= 1.0);
    // Both limits hold afterwards (rounding slack only).
    assert_true(c.linear_speed_mps() <= limits.max_speed_mps * (1.0 + 1e-12));
    assert_true(std::fabs(c.turn_radps) <= limits.max_turn_radps * (1.0 + 1e-12));
    // One factor for every component: the command is a positive multiple of the original.
    assert_close(c.velocity_mps.x(), factor * original.velocity_mps.x(), 1e-300, 1e-15);
    assert_close(c.velocity_mps.y(), factor * original.velocity_mps.y(), 1e-300, 1e-15);
    assert_close(c.forward_mps, factor * original.forward_mps, 1e-300, 1e-15);
    assert_close(c.turn_radps, factor * original.turn_radps, 1e-300, 1e-15);
    const bool within = original.linear_speed_mps() <= limits.max_speed_mps &&
                        std::fabs(original.turn_radps) <= limits.max_turn_radps;
    if (within) {
      // Nothing to do: factor 1 and the command untouched, bit for bit.
      assert_true(factor == 1.0);
      assert_true(c.velocity_mps == original.velocity_mps && c.forward_mps == original.forward_mps &&
                  c.turn_radps == original.turn_radps);
    } else {
      ++limited;
      // The largest factor that satisfies both limits: one of them is met with equality.
      const double expected = std::fmin(
          original.linear_speed_mps() > limits.max_speed_mps ? limits.max_speed_mps / original.linear_speed_mps() : 1.0,
          std::fabs(original.turn_radps) > limits.max_turn_radps ? limits.max_turn_radps / std::fabs(original.turn_radps) : 1.0);
      assert_close(factor, expected, 0.0, 1e-15);
      const double tightest = std::fmax(c.linear_speed_mps() / limits.max_speed_mps,
                                        std::fabs(c.turn_radps) / limits.max_turn_radps);
      assert_close(tightest, 1.0, 0.0, 1e-12);
    }
  }
  assert_true(limited > 1000);
}

void stop_command_and_speed(void** /*state*/) {
  const Command s = Command::stop(DynamicsKind::unicycle);
  assert_true(s.dynamics == DynamicsKind::unicycle);
  assert_true(s.velocity_mps.isZero(0.0) && s.forward_mps == 0.0 && s.turn_radps == 0.0);
  Command back = s;
  back.forward_mps = -0.7;  // reversing counts as speed too
  assert_close(back.linear_speed_mps(), 0.7, 0.0, 0.0);
  const Limits limits{0.5, 1.0};
  assert_close(saturate(limits, back), 0.5 / 0.7, 0.0, 1e-15);
  assert_close(back.forward_mps, -0.5, 0.0, 1e-15);
}

void validate_rejects_bad_limits(void** /*state*/) {
  assert_status(dfcov::ctrl::validate(Limits{1.0, 1.0}), Status::ok);
  assert_status(dfcov::ctrl::validate(Limits{0.0, 1.0}), Status::invalid_argument);
  assert_status(dfcov::ctrl::validate(Limits{1.0, -1.0}), Status::invalid_argument);
  assert_status(dfcov::ctrl::validate(Limits{std::nan(""), 1.0}), Status::not_finite);
  assert_status(dfcov::ctrl::validate(Limits{1.0, INFINITY}), Status::not_finite);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(single_integrator_follows_minus_gradient),
      cmocka_unit_test(unicycle_direct_is_minus_g_transpose_gradient_and_descends),
      cmocka_unit_test(look_ahead_point_moves_at_minus_gradient),
      cmocka_unit_test(automatic_steering_maps_like_direct),
      cmocka_unit_test(saturation_keeps_direction_and_respects_both_limits),
      cmocka_unit_test(stop_command_and_speed),
      cmocka_unit_test(validate_rejects_bad_limits),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
