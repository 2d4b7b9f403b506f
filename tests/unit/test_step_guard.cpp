// The discrete-time step guard (step_guard.hpp): adversarial groups of single integrators and
// unicycles placed just outside the safety radius r, given arbitrary commands (huge ones aimed
// at each other, unicycles spinning), each scaled by step_guard_scale from the same snapshot
// and integrated exactly over the period. No pair may come within r at the end of the step or
// at any of 20 intermediate instants; the header's stronger claim, a final distance of at least
// r + (1 − 2·share)(ρ − r), is checked too. Also: the guard leaves motion away from neighbours
// alone, and approach_bound_m bounds the real projected displacement at every instant.
//
// Tolerances: all geometric claims are inequalities that hold exactly in real arithmetic; the
// checks allow 1e-12 m of rounding (positions are ≤ 100 m, so ~1e3 ulps).
#include <cmath>

#include "dfcov/controller/decide/step_guard.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::kPi;
using dfcov::Pose;
using dfcov::Span;
using dfcov::Status;
using dfcov::Vec2;
using dfcov::ctrl::approach_bound_m;
using dfcov::ctrl::Command;
using dfcov::ctrl::DynamicsKind;
using dfcov::ctrl::step_guard_scale;
using dfcov::ctrl::StepGuardParams;
using dfcov::test::Rng;

constexpr int kMaxGroup = 6;
constexpr int kSubSteps = 20;
constexpr double kSlack_m = 1e-12;

// Exact motion under a command held for t seconds: a straight line for a single integrator,
// the arc for a unicycle, written as chord·[cos, sin](θ + ωt/2) with chord = v t sinc(ωt/2)
// so that small ω loses no precision.
Vec2 position_after(const Pose& p, const Command& c, double t) {
  if (c.dynamics == DynamicsKind::single_integrator) return p.position() + c.velocity_mps * t;
  const double half = 0.5 * c.turn_radps * t;
  const double sinc = half == 0.0 ? 1.0 : std::sin(half) / half;
  const double chord = c.forward_mps * t * sinc;
  return Vec2(p.x_m + chord * std::cos(p.theta_rad + half), p.y_m + chord * std::sin(p.theta_rad + half));
}

Command random_command(Rng& rng, DynamicsKind kind, const Pose& self, const Vec2& target) {
  Command c;
  c.dynamics = kind;
  const double magnitude = std::pow(10.0, rng.uniform(-2.0, 3.0));  // up to 1000 m/s
  const Vec2 to_target = target - self.position();
  const double aim = std::atan2(to_target.y(), to_target.x());
  if (kind == DynamicsKind::single_integrator) {
    // Half of them straight at the target, the rest anywhere.
    const double dir = rng.chance(0.5) ? aim : rng.angle();
    c.velocity_mps = magnitude * Vec2(std::cos(dir), std::sin(dir));
    c.turn_radps = rng.uniform(-10.0, 10.0);
  } else {
    c.forward_mps = rng.chance(0.8) ? magnitude : -magnitude;
    switch (rng.integer(0, 3)) {
      case 0: c.turn_radps = 0.0; break;                                       // straight
      case 1: c.turn_radps = rng.uniform(-5.0, 5.0); break;                     // gentle arcs
      case 2: c.turn_radps = std::pow(10.0, rng.uniform(0.0, 4.0)) * (rng.chance(0.5) ? 1 : -1); break;  // spinning
      default: c.turn_radps = rng.uniform(-1e-9, 1e-9); break;                 // nearly straight
    }
  }
  return c;
}

// A group where every pair is above r and at least one pair is within a hair of it.
int draw_group(Rng& rng, double r, Pose* poses) {
  const int n = rng.integer(2, kMaxGroup);
  poses[0] = Pose{rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.angle()};
  for (int i = 1; i < n; ++i) {
    for (;;) {
      const int anchor = rng.integer(0, i - 1);
      // Gap above r: from 1e-9·r (touching) to 0.5·r, log-uniform.
      const double gap = r * std::pow(10.0, rng.uniform(-9.0, std::log10(0.5)));
      const double dir = rng.angle();
      const Vec2 q = poses[anchor].position() + (r + gap) * Vec2(std::cos(dir), std::sin(dir));
      bool clear = true;
      for (int k = 0; k < i; ++k) clear &= (q - poses[k].position()).norm() > r * (1.0 + 1e-10);
      if (clear) {
        poses[i] = Pose{q.x(), q.y(), rng.angle()};
        break;
      }
    }
  }
  return n;
}

StepGuardParams random_params(Rng& rng) {
  StepGuardParams p;
  p.safety_m = rng.uniform(0.2, 1.0);
  p.period_s = rng.uniform(0.01, 0.5);
  const double shares[] = {0.45, 0.25, 0.49, 0.1};
  p.share = shares[rng.integer(0, 3)];
  assert_status(dfcov::ctrl::validate(p), Status::ok);
  return p;
}

void no_pair_crosses_the_safety_radius(void** /*state*/) {
  Rng rng(1);
  int scaled_down = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const StepGuardParams params = random_params(rng);
    Pose poses[kMaxGroup];
    const int n = draw_group(rng, params.safety_m, poses);
    Command commands[kMaxGroup];
    for (int i = 0; i < n; ++i) {
      const DynamicsKind kind = rng.chance(0.5) ? DynamicsKind::single_integrator : DynamicsKind::unicycle;
      // Aim at the nearest other agent: the most dangerous choice.
      int nearest = i == 0 ? 1 : 0;
      for (int j = 0; j < n; ++j) {
        if (j != i && (poses[j].position() - poses[i].position()).norm() <
                          (poses[nearest].position() - poses[i].position()).norm()) {
          nearest = j;
        }
      }
      commands[i] = random_command(rng, kind, poses[i], poses[nearest].position());
      if (kind == DynamicsKind::unicycle && rng.chance(0.5)) {
        // Face the neighbour and drive at it.
        const Vec2 d = poses[nearest].position() - poses[i].position();
        poses[i].theta_rad = std::atan2(d.y(), d.x()) + rng.uniform(-0.3, 0.3);
      }
    }
    // Every agent scales its own command from the same snapshot of the others' positions.
    Command scaled[kMaxGroup];
    for (int i = 0; i < n; ++i) {
      Vec2 others[kMaxGroup];
      int m = 0;
      for (int j = 0; j < n; ++j) {
        if (j != i) others[m++] = poses[j].position();
      }
      const double s = step_guard_scale(params, poses[i], commands[i], Span<const Vec2>(others, static_cast<std::size_t>(m)));
      assert_true(s >= 0.0 && s <= 1.0);
      if (s < 1.0) ++scaled_down;
      scaled[i] = commands[i];
      scaled[i].scale(s);
    }
    // Integrate exactly and look at the end of the step and at every sub-step.
    for (int k = 1; k <= kSubSteps; ++k) {
      const double t = params.period_s * k / kSubSteps;
      Vec2 at[kMaxGroup];
      for (int i = 0; i < n; ++i) at[i] = position_after(poses[i], scaled[i], t);
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
          const double before = (poses[i].position() - poses[j].position()).norm();
          const double now = (at[i] - at[j]).norm();
          const double promised = params.safety_m + (1.0 - 2.0 * params.share) * (before - params.safety_m);
          if (!(now > params.safety_m) || !(now >= promised - kSlack_m)) {
            print_error("trial %d, agents %d/%d at t = %.6g s: distance %.17g m (was %.17g, r %.17g, promised %.17g)\n",
                        trial, i, j, t, now, before, params.safety_m, promised);
            fail();
          }
        }
      }
    }
  }
  print_message("%d of the commands were scaled down by the guard\n", scaled_down);
  assert_true(scaled_down > 4000);  // the guard really had to act in most groups
}

// Many steps in a row with everyone driving flat out at the group's centre: the gaps shrink
// geometrically (by up to 1 − 2·share per step) but no pair ever gets within r. A trial ends
// once the smallest gap falls below 1e-9·r: further on, the gap approaches the rounding of the
// positions themselves (ε·|q| ≈ 1e-15 m) and no floating-point guard can resolve it.
void repeated_steps_towards_each_other_stay_safe(void** /*state*/) {
  Rng rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    const StepGuardParams params = random_params(rng);
    Pose poses[kMaxGroup];
    const int n = draw_group(rng, params.safety_m, poses);
    DynamicsKind kinds[kMaxGroup];
    for (int i = 0; i < n; ++i) kinds[i] = rng.chance(0.5) ? DynamicsKind::single_integrator : DynamicsKind::unicycle;
    for (int step = 0; step < 100; ++step) {
      double smallest_gap = INFINITY;
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
          smallest_gap = std::fmin(smallest_gap, (poses[i].position() - poses[j].position()).norm() - params.safety_m);
        }
      }
      if (smallest_gap < 1e-9 * params.safety_m) break;
      Vec2 centre = Vec2::Zero();
      for (int i = 0; i < n; ++i) centre += poses[i].position() / n;
      Command scaled[kMaxGroup];
      for (int i = 0; i < n; ++i) {
        Command c;
        c.dynamics = kinds[i];
        const Vec2 d = centre - poses[i].position();
        if (kinds[i] == DynamicsKind::single_integrator) {
          c.velocity_mps = 1e3 * d.normalized();
        } else {
          poses[i].theta_rad = std::atan2(d.y(), d.x());  // heading straight at the centre
          c.forward_mps = 1e3;
          c.turn_radps = rng.uniform(-50.0, 50.0);
        }
        Vec2 others[kMaxGroup];
        int m = 0;
        for (int j = 0; j < n; ++j) {
          if (j != i) others[m++] = poses[j].position();
        }
        c.scale(step_guard_scale(params, poses[i], c, Span<const Vec2>(others, static_cast<std::size_t>(m))));
        scaled[i] = c;
      }
      for (int k = 1; k <= kSubSteps; ++k) {
        const double t = params.period_s * k / kSubSteps;
        for (int i = 0; i < n; ++i) {
          for (int j = i + 1; j < n; ++j) {
            const double d = (position_after(poses[i], scaled[i], t) - position_after(poses[j], scaled[j], t)).norm();
            if (!(d > params.safety_m)) {
              print_error("trial %d step %d: agents %d/%d at %.17g m, r = %.17g\n", trial, step, i, j, d, params.safety_m);
              fail();
            }
          }
        }
      }
      for (int i = 0; i < n; ++i) {
        const Vec2 q = position_after(poses[i], scaled[i], params.period_s);
        poses[i] = Pose{q.x(), q.y(), poses[i].theta_rad + scaled[i].turn_radps * params.period_s};
      }
    }
  }
}

// Every agent sees the others as they were `lag` steps ago (a radio or DDS delay), knows their
// speed bound, and gives the guard the uncertainty v_max·age. Commands are adversarial (at the
// others' last seen positions, at full speed, or anywhere). No pair may come within r over 150
// steps. Control: the same runs with the uncertainty withheld must cross r in some trials, so
// the test fails if the guard ignored the ages.
int crossings_with_stale_poses(bool with_uncertainty) {
  Rng rng(5);
  constexpr int kLagMax = 4;
  int crossings = 0;
  for (int trial = 0; trial < 150; ++trial) {
    StepGuardParams params{0.5, 0.05, 0.45};
    const double v_max = 2.0;
    const int lag = rng.integer(1, kLagMax);
    Pose poses[kMaxGroup];
    const int n = draw_group(rng, 0.6, poses);
    Vec2 history[kLagMax + 1][kMaxGroup];  // history[k]: positions k steps ago
    for (int k = 0; k <= kLagMax; ++k) {
      for (int i = 0; i < n; ++i) history[k][i] = poses[i].position();
    }
    bool crossed = false;
    for (int step = 0; step < 150 && !crossed; ++step) {
      Command scaled[kMaxGroup];
      for (int i = 0; i < n; ++i) {
        dfcov::ctrl::GuardBody bodies[kMaxGroup];
        int m = 0;
        for (int j = 0; j < n; ++j) {
          if (j == i) continue;
          bodies[m++] = {history[lag][j], with_uncertainty ? v_max * lag * params.period_s : 0.0};
        }
        Command c;
        c.dynamics = DynamicsKind::single_integrator;
        const Vec2 target = bodies[rng.integer(0, m - 1)].position;
        const double dir = rng.chance(0.7) ? std::atan2(target.y() - poses[i].y_m, target.x() - poses[i].x_m) : rng.angle();
        c.velocity_mps = v_max * Vec2(std::cos(dir), std::sin(dir));
        c.scale(step_guard_scale(params, poses[i], c, Span<const dfcov::ctrl::GuardBody>(bodies, static_cast<std::size_t>(m))));
        scaled[i] = c;
      }
      for (int i = 0; i < n; ++i) poses[i] = Pose{poses[i].x_m + scaled[i].velocity_mps.x() * params.period_s,
                                                 poses[i].y_m + scaled[i].velocity_mps.y() * params.period_s, 0.0};
      for (int k = kLagMax; k > 0; --k) {
        for (int i = 0; i < n; ++i) history[k][i] = history[k - 1][i];
      }
      for (int i = 0; i < n; ++i) history[0][i] = poses[i].position();
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) crossed |= !((poses[i].position() - poses[j].position()).norm() > params.safety_m);
      }
    }
    crossings += crossed ? 1 : 0;
  }
  return crossings;
}

void stale_poses_never_cross_the_safety_radius(void** /*state*/) {
  assert_int_equal(crossings_with_stale_poses(true), 0);
  const int without = crossings_with_stale_poses(false);
  print_message("without the pose-age uncertainty %d of 150 trials crossed r\n", without);
  assert_true(without > 0);
}

// Motion that never reduces the projection onto any neighbour direction is not limited.
void motion_away_is_not_limited(void** /*state*/) {
  Rng rng(3);
  for (int trial = 0; trial < 2000; ++trial) {
    StepGuardParams params = random_params(rng);
    const Pose self{rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.angle()};
    const double towards = rng.angle();
    const Vec2 u(std::cos(towards), std::sin(towards));
    const Vec2 neighbour = self.position() + params.safety_m * (1.0 + 1e-6) * u;  // touching
    Command c;
    if (rng.chance(0.5)) {
      c.dynamics = DynamicsKind::single_integrator;
      // Away, or sideways (no component towards the neighbour).
      const double dir = towards + kPi + rng.uniform(-kPi / 2.0, kPi / 2.0);
      c.velocity_mps = std::pow(10.0, rng.uniform(-2.0, 3.0)) * Vec2(std::cos(dir), std::sin(dir));
      c.turn_radps = rng.uniform(-100.0, 100.0);
    } else {
      c.dynamics = DynamicsKind::unicycle;
      // Heading away with a turn that keeps the whole arc in the half-plane facing away.
      const double margin = rng.uniform(0.0, kPi / 2.0);
      const double offset = rng.uniform(-margin, margin);
      const double room = kPi / 2.0 - std::fabs(offset);
      Pose p = self;
      p.theta_rad = towards + kPi + offset;
      c.forward_mps = std::pow(10.0, rng.uniform(-2.0, 3.0));
      c.turn_radps = rng.uniform(-1.0, 1.0) * room / params.period_s;
      if (rng.chance(0.3)) {
        // Or reversing with the heading pointing at the neighbour: the motion is still away.
        p.theta_rad = towards + offset;
        c.forward_mps = -c.forward_mps;
      }
      const double s = step_guard_scale(params, p, c, Span<const Vec2>(&neighbour, 1));
      if (!(s == 1.0)) {
        print_error("unicycle moving away was scaled by %.17g\n", s);
        fail();
      }
      continue;
    }
    assert_true(step_guard_scale(params, self, c, Span<const Vec2>(&neighbour, 1)) == 1.0);
  }
  // A stopped agent is never limited, however close its neighbours.
  const Vec2 near(0.5 * (1.0 + 1e-9), 0.0);
  assert_true(step_guard_scale(StepGuardParams{}, Pose{}, Command::stop(DynamicsKind::unicycle),
                               Span<const Vec2>(&near, 1)) == 1.0);
}

// Already at (or inside) r and moving closer: the only safe factor is 0.
void approaching_inside_the_safety_radius_stops(void** /*state*/) {
  StepGuardParams params;
  Command c;
  c.dynamics = DynamicsKind::single_integrator;
  c.velocity_mps = Vec2(1.0, 0.0);
  for (double d : {0.5, 0.45, 0.1}) {
    const Vec2 neighbour(d, 0.0);
    assert_true(step_guard_scale(params, Pose{}, c, Span<const Vec2>(&neighbour, 1)) == 0.0);
  }
}

// approach_bound_m(towards) must bound (x(t) − x(0))·[cos, sin](towards) for every t in the
// period; for a single integrator it is exactly the end-of-step projection (or 0).
void approach_bound_covers_every_instant(void** /*state*/) {
  Rng rng(4);
  int tight = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Pose p{rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0), rng.angle() * 3.0};  // θ not wrapped
    const DynamicsKind kind = rng.chance(0.3) ? DynamicsKind::single_integrator : DynamicsKind::unicycle;
    const Command c = random_command(rng, kind, p, Vec2(rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0)));
    const double period = rng.uniform(0.01, 1.0);
    const double towards = rng.angle() + 2.0 * kPi * rng.integer(-2, 2);
    const Vec2 u(std::cos(towards), std::sin(towards));
    const double bound = approach_bound_m(p, c, period, towards);
    assert_true(bound >= 0.0);
    double worst = 0.0;
    for (int k = 1; k <= 200; ++k) {
      const double t = period * k / 200.0;
      const double along = (position_after(p, c, t) - p.position()).dot(u);
      worst = std::fmax(worst, along);
      if (!(along <= bound + kSlack_m * (1.0 + bound))) {
        print_error("trial %d t %.6g: projection %.17g exceeds the bound %.17g (v %.6g, w %.6g, θ %.6g, towards %.6g)\n",
                    trial, t, along, bound, kind == DynamicsKind::unicycle ? c.forward_mps : c.velocity_mps.norm(),
                    c.turn_radps, p.theta_rad, towards);
        fail();
      }
    }
    if (kind == DynamicsKind::single_integrator) {
      assert_close(bound, std::fmax(0.0, c.velocity_mps.dot(u) * period), 1e-12, 1e-12);
    } else if (bound > 0.0 && worst >= 0.5 * bound) {
      ++tight;
    }
  }
  assert_true(tight > 1000);  // the unicycle bound is not vacuous either
}

void validate_rejects_bad_parameters(void** /*state*/) {
  assert_status(dfcov::ctrl::validate(StepGuardParams{0.5, 0.05, 0.45}), Status::ok);
  assert_status(dfcov::ctrl::validate(StepGuardParams{0.5, 0.05, 0.5}), Status::invalid_argument);
  assert_status(dfcov::ctrl::validate(StepGuardParams{0.5, 0.05, 0.0}), Status::invalid_argument);
  assert_status(dfcov::ctrl::validate(StepGuardParams{0.5, 0.0, 0.45}), Status::invalid_argument);
  assert_status(dfcov::ctrl::validate(StepGuardParams{0.0, 0.05, 0.45}), Status::invalid_argument);
  assert_status(dfcov::ctrl::validate(StepGuardParams{std::nan(""), 0.05, 0.45}), Status::not_finite);
  assert_status(dfcov::ctrl::validate(StepGuardParams{0.5, INFINITY, 0.45}), Status::not_finite);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(no_pair_crosses_the_safety_radius),
      cmocka_unit_test(repeated_steps_towards_each_other_stay_safe),
      cmocka_unit_test(stale_poses_never_cross_the_safety_radius),
      cmocka_unit_test(motion_away_is_not_limited),
      cmocka_unit_test(approaching_inside_the_safety_radius_stops),
      cmocka_unit_test(approach_bound_covers_every_instant),
      cmocka_unit_test(validate_rejects_bad_parameters),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
