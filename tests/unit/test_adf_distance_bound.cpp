// AdfDistanceBound (docs/framework.md §9.2): the change of a neighbour's window-truncated ADF
// at a cell, over every pose within its reach and turn, never exceeds the bound at the cell's
// distance; the bound never exceeds adf_period_bound; and it falls with the ADF's decay, which
// is all it is for.
#include <algorithm>
#include <cmath>

#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/adf/adf_distance_bound.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::kPi;
using dfcov::Pose;
using dfcov::Vec2;
using dfcov::ctrl::AdfDistanceBound;
using dfcov::ctrl::AdfKind;
using dfcov::ctrl::AdfParams;
using dfcov::test::Rng;

AdfParams random_adf(Rng& rng, int kind) {
  AdfParams p;
  p.amplitude = rng.uniform(0.5, 3.0);
  p.window_sigmas = rng.chance(0.6) ? 4.0 : rng.uniform(1.5, 4.0);
  switch (kind) {
    case 0:
      p.kind = AdfKind::gaussian;
      p.sigma_x_m = p.sigma_y_m = rng.uniform(0.5, 3.0);
      break;
    case 1:
      p.kind = AdfKind::field_of_view;
      p.sigma_x_m = p.sigma_y_m = rng.uniform(0.5, 3.0);
      p.fov_slope_per_m = rng.uniform(0.5, 6.0);
      p.fov_angle_rad = rng.uniform(kPi / 6.0, 2.0 * kPi);
      break;
    case 2:  // no radial form: the constant bound
      p.kind = AdfKind::gaussian;
      p.sigma_x_m = rng.uniform(1.0, 3.0);
      p.sigma_y_m = p.sigma_x_m / rng.uniform(1.2, 4.0);
      break;
    default:
      p.kind = AdfKind::polynomial;
      p.radius_m = rng.uniform(1.5, 6.0);
      break;
  }
  assert_status(dfcov::ctrl::validate(p), dfcov::Status::ok);
  return p;
}

// The truncated ADF at q: 0 outside its window box.
double truncated(const AdfParams& p, const Pose& pose, const Vec2& q) {
  const dfcov::Box w = dfcov::ctrl::adf_window(p, pose);
  if (q.x() < w.min_x_m || q.x() > w.max_x_m || q.y() < w.min_y_m || q.y() > w.max_y_m) return 0.0;
  return dfcov::ctrl::adf_value(p, pose, q);
}

void bound_holds_for_every_sampled_move(void** /*state*/) {
  Rng rng(7);
  double worst_ratio = 0.0;  // max |δ| / bound over samples with a bound > 0
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const AdfParams p = random_adf(rng, trial % 4);
    const double reach_m = std::pow(10.0, rng.uniform(-1.3, std::log10(1.5)));
    const double turn_rad = rng.chance(0.2) ? 0.0 : rng.uniform(0.05, 1.2);
    const double cell_m = rng.chance(0.5) ? 0.5 : 1.0;
    AdfDistanceBound bound;
    bound.set(p, reach_m, turn_rad, cell_m);
    assert_close(bound.largest(), dfcov::ctrl::adf_period_bound(p, reach_m, turn_rad), 0.0, 0.0);
    const Pose pose{0.0, 0.0, rng.angle()};
    const double half = dfcov::ctrl::adf_window(p, pose).max_x_m + reach_m + cell_m;
    for (int c = 0; c < 40; ++c) {
      const Vec2 q(rng.uniform(-half, half), rng.uniform(-half, half));
      const double b = bound.at(q.x(), q.y());
      assert_true(b >= 0.0 && b <= bound.largest());
      const double before = truncated(p, pose, q);
      double most = 0.0;
      for (int m = 0; m < 60; ++m) {
        const double dir = rng.angle();
        const double dist = (m % 3 == 0 ? 1.0 : std::sqrt(rng.unit())) * reach_m * (1.0 - 1e-12);
        const double turn = (m % 2 == 0 ? (rng.chance(0.5) ? 1.0 : -1.0) : rng.uniform(-1.0, 1.0)) * turn_rad * (1.0 - 1e-12);
        const Pose moved{dist * std::cos(dir), dist * std::sin(dir), pose.theta_rad + turn};
        most = std::max(most, std::fabs(truncated(p, moved, q) - before));
      }
      if (!(most <= b + 1e-12)) {
        fail_msg("kind %d σ (%.3f, %.3f) w %.2f reach %.3f turn %.3f at (%.3f, %.3f): change %.6g > bound %.6g",
                 static_cast<int>(p.kind), p.sigma_x_m, p.sigma_y_m, p.window_sigmas, reach_m, turn_rad, q.x(),
                 q.y(), most, b);
      }
      if (b > 0.0) worst_ratio = std::max(worst_ratio, most / b);
      ++checked;
    }
  }
  print_message("%d cells: max sampled change / bound %.3f\n", checked, worst_ratio);
}

// The thesis agents (A = 3, σ = 3, k = 2, 4σ windows) moving 0.1 m and turning 0.1 rad: at 9 m
// (3σ) a field of view can change a cell by under a tenth of its worst cell's bound, and an
// isotropic Gaussian's bound is largest about σ from its centre, not at it.
void bound_follows_the_decay(void** /*state*/) {
  AdfParams fov;
  fov.kind = AdfKind::field_of_view;
  fov.amplitude = 3.0;
  fov.sigma_x_m = fov.sigma_y_m = 3.0;
  fov.fov_slope_per_m = 2.0;
  AdfDistanceBound b;
  b.set(fov, 0.1, 0.1, 0.5);
  print_message("field of view: largest %.4f, at 0 m %.4f, 3 m %.4f, 9 m %.4f\n", b.largest(), b.at(0.0, 0.0),
                b.at(3.0, 0.0), b.at(9.0, 0.0));
  assert_true(b.at(9.0, 0.0) < 0.1 * b.largest());
  AdfParams gauss = fov;
  gauss.kind = AdfKind::gaussian;
  b.set(gauss, 0.1, 0.0, 0.5);
  print_message("gaussian: largest %.4f, at 0 m %.4f, 3 m %.4f, 9 m %.4f\n", b.largest(), b.at(0.0, 0.0),
                b.at(3.0, 0.0), b.at(9.0, 0.0));
  assert_true(b.at(0.0, 0.0) < 0.25 * b.at(3.0, 0.0));
  assert_true(b.at(9.0, 0.0) < 0.1 * b.at(3.0, 0.0));
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(bound_holds_for_every_sampled_move),
      cmocka_unit_test(bound_follows_the_decay),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
