#pragma once
// A random descriptor of any kind for the controller's property tests: sizes a 1 m grid can
// hold, anisotropic Gaussians with either axis the longer, fields of view from narrow to
// whole, and now and then a short window (its edge jump is large). Include after
// dfcov_test.hpp (Rng, assert_status).
#include <utility>

#include "dfcov/common/geometry.hpp"
#include "dfcov/controller/adf/adf.hpp"

namespace dfcov::test {

inline ctrl::AdfParams random_adf(Rng& rng) {
  ctrl::AdfParams p;
  p.amplitude = rng.uniform(0.5, 3.0);
  switch (rng.integer(0, 3)) {
    case 0:
      p.kind = ctrl::AdfKind::gaussian;
      p.sigma_x_m = p.sigma_y_m = rng.uniform(1.0, 3.0);
      break;
    case 1:
      p.kind = ctrl::AdfKind::gaussian;
      p.sigma_x_m = rng.uniform(1.0, 3.0);
      p.sigma_y_m = p.sigma_x_m / rng.uniform(1.2, 4.0);
      if (rng.chance(0.5)) std::swap(p.sigma_x_m, p.sigma_y_m);
      break;
    case 2:
      p.kind = ctrl::AdfKind::field_of_view;
      p.sigma_x_m = p.sigma_y_m = rng.uniform(1.0, 3.0);
      p.fov_slope_per_m = rng.uniform(0.5, 6.0);
      p.fov_angle_rad = rng.uniform(kPi / 6.0, 2.0 * kPi);
      break;
    default:
      p.kind = ctrl::AdfKind::polynomial;
      p.radius_m = rng.uniform(1.5, 6.0);
      break;
  }
  p.window_sigmas = rng.chance(0.7) ? 4.0 : rng.uniform(1.5, 4.0);
  assert_status(ctrl::validate(p), Status::ok);
  return p;
}

}  // namespace dfcov::test
