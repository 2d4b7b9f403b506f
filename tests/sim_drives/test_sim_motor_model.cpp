// The emulated drive's motor model (host_sim/drives/motor_model.hpp) against closed forms:
// the first-order exponential where the acceleration limit is not reached, constant
// acceleration then the exponential where it is, and independence from the step size.
#include <cmath>
#include <limits>

#include "drives/motor_model.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Status;
using dfcov::sim::MotorModel;
using dfcov::sim::MotorParams;
using dfcov::test::Rng;

MotorModel make(double tau_s, double accel_revps2, double vel_limit_revps) {
  MotorModel model;
  assert_status(model.configure(MotorParams{tau_s, accel_revps2, vel_limit_revps}), Status::ok);
  return model;
}

// From rest toward v*: v = v*(1 − e^(−t/τ)), x = v*t − v*τ(1 − e^(−t/τ)).
void follows_the_exponential_below_the_accel_limit(void** /*state*/) {
  const double tau_s = 0.08;
  const double target = 3.0;
  MotorModel model = make(tau_s, 1000.0, 20.0);  // a·τ = 80 > 3: never saturated
  assert_status(model.set_target_revps(target), Status::ok);
  Rng rng(11);
  double t = 0.0;
  while (t < 1.0) {
    const double dt = rng.uniform(1e-4, 0.03);
    model.step(dt);
    t += dt;
    const double decay = std::exp(-t / tau_s);
    assert_close(model.velocity_revps(), target * (1.0 - decay), 1e-12, 1e-12);
    assert_close(model.position_rev(), target * t - target * tau_s * (1.0 - decay), 1e-12, 1e-11);
  }
}

// 0 → 5 rev/s with a = 10 rev/s², τ = 0.05 s: the knee is a·τ = 0.5 rev/s of error, so the
// speed ramps at a until 4.5 rev/s (t1 = 0.45 s) and then closes the last 0.5 exponentially.
void respects_the_accel_limit_then_joins_the_exponential(void** /*state*/) {
  const double a = 10.0;
  const double tau_s = 0.05;
  MotorModel model = make(tau_s, a, 20.0);
  assert_status(model.set_target_revps(5.0), Status::ok);
  const double t1 = 0.45;
  const double dt = 0.001;
  double previous = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    model.step(dt);
    const double t = k * dt;
    const double v = model.velocity_revps();
    assert_true(std::fabs(v - previous) <= a * dt * (1.0 + 1e-9));
    if (t <= t1) {
      assert_close(v, a * t, 1e-9, 0.0);
      assert_close(model.position_rev(), 0.5 * a * t * t, 1e-9, 0.0);
    } else {
      const double decay = std::exp(-(t - t1) / tau_s);
      assert_close(v, 5.0 - 0.5 * decay, 1e-9, 0.0);
      const double x1 = 0.5 * a * t1 * t1;
      assert_close(model.position_rev(), x1 + 5.0 * (t - t1) - 0.5 * tau_s * (1.0 - decay), 1e-9, 0.0);
    }
    previous = v;
  }
}

// Exact for any dt: one big step equals many small ones, saturated or not, up or down.
void any_step_size_gives_the_same_trajectory(void** /*state*/) {
  Rng rng(12);
  for (int trial = 0; trial < 200; ++trial) {
    const double tau_s = rng.uniform(0.01, 0.5);
    const double a = rng.uniform(1.0, 100.0);
    MotorModel coarse = make(tau_s, a, 20.0);
    MotorModel fine = make(tau_s, a, 20.0);
    const double target = rng.uniform(-20.0, 20.0);
    (void)coarse.set_target_revps(target);
    (void)fine.set_target_revps(target);
    const double total_s = rng.uniform(0.01, 3.0);
    coarse.step(total_s);
    const int pieces = rng.integer(2, 500);
    for (int i = 0; i < pieces; ++i) fine.step(total_s / pieces);
    assert_close(fine.velocity_revps(), coarse.velocity_revps(), 1e-9, 1e-9);
    assert_close(fine.position_rev(), coarse.position_rev(), 1e-9, 1e-9);
  }
}

void huge_steps_settle_without_overshoot(void** /*state*/) {
  for (const double a : {std::numeric_limits<double>::infinity(), 5.0}) {
    MotorModel model = make(0.05, a, 20.0);
    (void)model.set_target_revps(-7.0);
    model.step(0.4);  // 8 τ
    assert_true(model.velocity_revps() >= -7.0 && model.velocity_revps() < 0.0);
    model.step(1e6);
    assert_close(model.velocity_revps(), -7.0, 1e-12, 0.0);
    assert_true(std::isfinite(model.position_rev()));
    (void)model.set_target_revps(0.0);
    model.step(1e6);
    assert_close(model.velocity_revps(), 0.0, 1e-12, 0.0);
  }
}

void set_point_clamped_and_checked(void** /*state*/) {
  MotorModel model = make(0.05, 100.0, 12.0);
  assert_status(model.set_target_revps(50.0), Status::ok);
  assert_close(model.target_revps(), 12.0, 0.0, 0.0);
  assert_status(model.set_target_revps(-50.0), Status::ok);
  assert_close(model.target_revps(), -12.0, 0.0, 0.0);
  assert_status(model.set_target_revps(std::nan("")), Status::not_finite);
  assert_close(model.target_revps(), -12.0, 0.0, 0.0);
  model.step(std::nan(""));
  model.step(-1.0);
  assert_close(model.velocity_revps(), 0.0, 0.0, 0.0);
}

void parameters_validated(void** /*state*/) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::nan("");
  assert_status(dfcov::sim::validate(MotorParams{0.05, inf, 20.0}), Status::ok);
  assert_status(dfcov::sim::validate(MotorParams{0.0, 10.0, 20.0}), Status::invalid_argument);
  assert_status(dfcov::sim::validate(MotorParams{-0.1, 10.0, 20.0}), Status::invalid_argument);
  assert_status(dfcov::sim::validate(MotorParams{0.05, 0.0, 20.0}), Status::invalid_argument);
  assert_status(dfcov::sim::validate(MotorParams{0.05, 10.0, -1.0}), Status::invalid_argument);
  assert_status(dfcov::sim::validate(MotorParams{nan, 10.0, 20.0}), Status::not_finite);
  assert_status(dfcov::sim::validate(MotorParams{0.05, nan, 20.0}), Status::not_finite);
  assert_status(dfcov::sim::validate(MotorParams{0.05, 10.0, inf}), Status::not_finite);
  assert_status(dfcov::sim::validate(MotorParams{inf, 10.0, 20.0}), Status::not_finite);
  MotorModel model = make(0.1, 10.0, 5.0);
  assert_status(model.configure(MotorParams{0.0, 10.0, 20.0}), Status::invalid_argument);
  assert_close(model.params().tau_s, 0.1, 0.0, 0.0);  // kept
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(follows_the_exponential_below_the_accel_limit),
      cmocka_unit_test(respects_the_accel_limit_then_joins_the_exponential),
      cmocka_unit_test(any_step_size_gives_the_same_trajectory),
      cmocka_unit_test(huge_steps_settle_without_overshoot),
      cmocka_unit_test(set_point_clamped_and_checked),
      cmocka_unit_test(parameters_validated),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
