// Agent Descriptor Functions (docs/framework.md §2): the analytic gradient of every ADF kind
// against central finite differences of its value, value consistency, the window that must
// contain the support, the compact support of the polynomial, the field-of-view conventions
// and parameter validation.
//
// Tolerances. Finite differences use a step h = 1e-5·L, L the ADF's smallest length scale
// (σ, 1/k or ρ) and 1e-5 rad in θ. The central difference then errs by about
// (h²/6)·|d'''| + ε·A/h ≈ 1e-10·A/L, so the gradient comparison allows
//   |analytic − fd| ≤ 1e-7·A/L (x, y) or 1e-7·A·(1 + reach) (θ) + 1e-6·|gradient|
// per component (reach = ‖q − Sp‖/L: the θ derivative grows with the lever arm).
// The same comparison must catch a gradient that is wrong by 0.1 %: the "mutant" check
// below applies it to 1.001 × the analytic gradient and requires that it fails.
#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>

#include "dfcov/common/grid.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/adf/adf_raster.hpp"
#include "dfcov/controller/adf/field_of_view.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::kPi;
using dfcov::Pose;
using dfcov::Status;
using dfcov::Vec2;
using dfcov::Vec3;
using dfcov::ctrl::AdfKind;
using dfcov::ctrl::AdfParams;
using dfcov::ctrl::AdfSample;
using dfcov::ctrl::adf_sample;
using dfcov::ctrl::adf_value;
using dfcov::ctrl::adf_window;
using dfcov::test::Rng;

constexpr int kSamplesPerCase = 1000;  // poses/points per ADF configuration (≥ 500 asked)

AdfParams gaussian(double amplitude, double sigma_x_m, double sigma_y_m) {
  AdfParams p;
  p.kind = AdfKind::gaussian;
  p.amplitude = amplitude;
  p.sigma_x_m = sigma_x_m;
  p.sigma_y_m = sigma_y_m;
  return p;
}

AdfParams field_of_view(double amplitude, double sigma_m, double slope_per_m, double angle_rad) {
  AdfParams p;
  p.kind = AdfKind::field_of_view;
  p.amplitude = amplitude;
  p.sigma_x_m = sigma_m;
  p.sigma_y_m = sigma_m;
  p.fov_slope_per_m = slope_per_m;
  p.fov_angle_rad = angle_rad;
  return p;
}

AdfParams polynomial(double amplitude, double radius_m) {
  AdfParams p;
  p.kind = AdfKind::polynomial;
  p.amplitude = amplitude;
  p.radius_m = radius_m;
  return p;
}

// The smallest length over which the ADF changes.
double length_scale_m(const AdfParams& p) {
  switch (p.kind) {
    case AdfKind::gaussian: return std::min(p.sigma_x_m, p.sigma_y_m);
    case AdfKind::field_of_view: return std::min(p.sigma_x_m, 1.0 / p.fov_slope_per_m);
    case AdfKind::polynomial: return p.radius_m;
  }
  return 1.0;
}

// Half of a mix: "near" points within about 1.5 length scales of the agent, where the value
// and the gradient are large; "far" points uniform over the whole window, down to its edges.
Vec2 point_in_window(Rng& rng, const AdfParams& params, const Pose& pose) {
  const dfcov::Box box = adf_window(params, pose);
  if (rng.chance(0.5)) {
    const double spread = 1.5 * length_scale_m(params);
    const Vec2 q(pose.x_m + rng.uniform(-spread, spread), pose.y_m + rng.uniform(-spread, spread));
    return q;
  }
  return Vec2(rng.uniform(box.min_x_m, box.max_x_m), rng.uniform(box.min_y_m, box.max_y_m));
}

struct GradientTolerance {
  double abs_xy;     // [A/m]
  double abs_theta;  // [A/rad]
  double rel;
};

GradientTolerance tolerance_for(const AdfParams& p, const Pose& pose, const Vec2& q) {
  const double scale = length_scale_m(p);
  const double reach = (q - pose.position()).norm() / scale;
  return GradientTolerance{1e-7 * p.amplitude / scale, 1e-7 * p.amplitude * (1.0 + reach), 1e-6};
}

bool gradient_matches(const Vec3& analytic, const Vec3& fd, const GradientTolerance& tol) {
  const double norm = analytic.norm();
  return std::fabs(analytic.x() - fd.x()) <= tol.abs_xy + tol.rel * norm &&
         std::fabs(analytic.y() - fd.y()) <= tol.abs_xy + tol.rel * norm &&
         std::fabs(analytic.z() - fd.z()) <= tol.abs_theta + tol.rel * norm;
}

Vec3 fd_gradient(const AdfParams& params, const Pose& pose, const Vec2& q) {
  const double h_m = 1e-5 * length_scale_m(params);
  const double h_rad = 1e-5;
  return dfcov::test::pose_gradient_fd([&](const Pose& p) { return adf_value(params, p, q); }, pose,
                                       h_m, h_rad);
}

// Checks value consistency and the gradient at kSamplesPerCase random poses and points, and
// that the comparison would have caught a 0.1 % error in most of them.
void check_gradients(const AdfParams& params, std::uint64_t seed) {
  assert_status(dfcov::ctrl::validate(params), Status::ok);
  Rng rng(seed);
  int mutants_caught = 0;
  int checked = 0;
  while (checked < kSamplesPerCase) {
    const Pose pose = rng.pose(-30.0, 30.0);
    const Vec2 q = point_in_window(rng, params, pose);
    if (params.kind == AdfKind::polynomial) {
      // The polynomial's second derivative jumps at ‖Δ‖ = ρ; a difference stencil straddling
      // it is not O(h²). Keep the stencil on one side (the outside is checked separately).
      const double gap_m = std::fabs((q - pose.position()).norm() - params.radius_m);
      if (gap_m < 1e-3 * params.radius_m) continue;
    }
    ++checked;
    const AdfSample s = adf_sample(params, pose, q);
    const double value = adf_value(params, pose, q);
    // The same formula evaluated twice: equal but for rounding (FMA contraction may differ).
    assert_close(s.value, value, 1e-300, 1e-14);
    assert_true(s.value >= 0.0 && s.value <= params.amplitude * (1.0 + 1e-15));

    const Vec3 fd = fd_gradient(params, pose, q);
    const GradientTolerance tol = tolerance_for(params, pose, q);
    if (!gradient_matches(s.gradient, fd, tol)) {
      print_error("kind %d pose (%.17g, %.17g, %.17g) q (%.17g, %.17g)\n", static_cast<int>(params.kind),
                  pose.x_m, pose.y_m, pose.theta_rad, q.x(), q.y());
      assert_vec_close(s.gradient, fd, tol.abs_xy, tol.rel);
      assert_close(s.gradient.z(), fd.z(), tol.abs_theta, tol.rel * s.gradient.norm());
    }
    if (!gradient_matches(1.001 * s.gradient, fd, tol)) ++mutants_caught;
  }
  // Far points have gradients near the absolute floor, so not every mutant can be seen there.
  if (mutants_caught < kSamplesPerCase / 3) {
    print_error("a 0.1 %% gradient error was caught in only %d of %d samples\n", mutants_caught,
                kSamplesPerCase);
    fail();
  }
}

void gaussian_isotropic_gradient_matches_finite_differences(void** /*state*/) {
  check_gradients(gaussian(3.0, 3.0, 3.0), 101);  // the thesis' agents (A = 3, σ = 3)
  check_gradients(gaussian(0.7, 0.5, 0.5), 102);
  Rng rng(103);
  for (int i = 0; i < 5; ++i) {
    const double sigma = rng.uniform(0.3, 6.0);
    check_gradients(gaussian(rng.uniform(0.1, 10.0), sigma, sigma), 104 + static_cast<std::uint64_t>(i));
  }
}

void gaussian_anisotropic_gradient_matches_finite_differences(void** /*state*/) {
  check_gradients(gaussian(3.0, 4.0, 1.0), 201);  // elongated along the heading
  check_gradients(gaussian(2.0, 0.5, 3.0), 202);  // elongated across it
  Rng rng(203);
  for (int i = 0; i < 5; ++i) {
    check_gradients(gaussian(rng.uniform(0.1, 10.0), rng.uniform(0.3, 6.0), rng.uniform(0.3, 6.0)),
                    204 + static_cast<std::uint64_t>(i));
  }
}

void field_of_view_gradient_matches_finite_differences(void** /*state*/) {
  check_gradients(field_of_view(3.0, 3.0, 2.0, kPi / 2.0), 301);  // the thesis' FoV agents
  check_gradients(field_of_view(3.0, 3.0, 2.0, kPi / 3.0), 302);
  check_gradients(field_of_view(1.0, 2.0, 0.5, kPi), 303);
  check_gradients(field_of_view(1.0, 2.0, 5.0, 1.5 * kPi), 304);
  check_gradients(field_of_view(2.0, 1.0, 2.0, 2.0 * kPi), 305);
  Rng rng(306);
  for (int i = 0; i < 3; ++i) {
    check_gradients(field_of_view(rng.uniform(0.1, 10.0), rng.uniform(0.5, 5.0), rng.uniform(0.3, 6.0),
                                  rng.uniform(0.1, 2.0 * kPi)),
                    307 + static_cast<std::uint64_t>(i));
  }
}

void polynomial_gradient_matches_finite_differences(void** /*state*/) {
  check_gradients(polynomial(3.0, 3.0), 401);
  check_gradients(polynomial(1.0, 0.4), 402);
  check_gradients(polynomial(5.0, 8.0), 403);
}

// The θ derivative must vanish exactly for heading-invariant ADFs, and is_heading_invariant
// must say which they are: the controller picks its steering from it.
void heading_invariance_is_reported_and_exact(void** /*state*/) {
  const AdfParams iso = gaussian(3.0, 3.0, 3.0);
  const AdfParams aniso = gaussian(3.0, 3.0, 2.0);
  const AdfParams fov = field_of_view(3.0, 3.0, 2.0, kPi / 2.0);
  const AdfParams poly = polynomial(3.0, 3.0);
  assert_true(dfcov::ctrl::is_heading_invariant(iso));
  assert_false(dfcov::ctrl::is_heading_invariant(aniso));
  assert_false(dfcov::ctrl::is_heading_invariant(fov));
  assert_true(dfcov::ctrl::is_heading_invariant(poly));
  Rng rng(501);
  for (int i = 0; i < 500; ++i) {
    const Pose pose = rng.pose(-10.0, 10.0);
    const Vec2 q(pose.x_m + rng.uniform(-5.0, 5.0), pose.y_m + rng.uniform(-5.0, 5.0));
    assert_true(std::fabs(adf_sample(iso, pose, q).gradient.z()) <= 1e-15 * 3.0);
    assert_true(adf_sample(poly, pose, q).gradient.z() == 0.0);
  }
}

// Conventions of (1.2): σx lies along the heading, σy across it; the peak is A at the agent.
void gaussian_axes_follow_the_heading(void** /*state*/) {
  const AdfParams p = gaussian(3.0, 4.0, 1.0);
  Rng rng(601);
  for (int i = 0; i < 500; ++i) {
    const Pose pose = rng.pose(-10.0, 10.0);
    const double along = rng.uniform(-8.0, 8.0);
    const double across = rng.uniform(-3.0, 3.0);
    const Vec2 heading(std::cos(pose.theta_rad), std::sin(pose.theta_rad));
    const Vec2 left(-heading.y(), heading.x());
    const Vec2 q = pose.position() + along * heading + across * left;
    const double expected = 3.0 * std::exp(-0.5 * (along * along / 16.0 + across * across / 1.0));
    assert_close(adf_value(p, pose, q), expected, 1e-15, 1e-12);
  }
  assert_close(adf_value(p, Pose{1.0, 2.0, 0.3}, Vec2(1.0, 2.0)), 3.0, 0.0, 1e-15);
}

// Every cell outside the window must be negligible: a Gaussian (or FoV, whose second factor is
// ≤ 1) outside the box of half-width w·σmax has Mahalanobis distance ≥ w, so its value is at
// most A·exp(−w²/2) (exp(−8) ≈ 3.4e-4 of A for the default w = 4). This is a bound, not an
// estimate, so it is asserted with only rounding slack.
void window_contains_the_support(void** /*state*/) {
  Rng rng(701);
  int outside_points = 0;
  for (int i = 0; i < 2000; ++i) {
    AdfParams p;
    switch (i % 3) {
      case 0: p = gaussian(rng.uniform(0.1, 5.0), rng.uniform(0.3, 5.0), rng.uniform(0.3, 5.0)); break;
      case 1: p = field_of_view(rng.uniform(0.1, 5.0), rng.uniform(0.3, 5.0), rng.uniform(0.3, 5.0), rng.uniform(0.1, 2.0 * kPi)); break;
      default: p = polynomial(rng.uniform(0.1, 5.0), rng.uniform(0.3, 5.0)); break;
    }
    p.window_sigmas = (i % 2 == 0) ? 4.0 : rng.uniform(1.0, 10.0);
    assert_status(dfcov::ctrl::validate(p), Status::ok);
    const Pose pose = rng.pose(-20.0, 20.0);
    const dfcov::Box box = adf_window(p, pose);
    // The prepared form used by the hot loops carries the same window.
    const dfcov::ctrl::PreparedAdf prepared = dfcov::ctrl::prepare_adf(p, pose);
    assert_true(prepared.window.min_x_m == box.min_x_m && prepared.window.max_x_m == box.max_x_m &&
                prepared.window.min_y_m == box.min_y_m && prepared.window.max_y_m == box.max_y_m);
    // The window is centred on the agent.
    assert_close(0.5 * (box.min_x_m + box.max_x_m), pose.x_m, 1e-12, 0.0);
    assert_close(0.5 * (box.min_y_m + box.max_y_m), pose.y_m, 1e-12, 0.0);
    const double half_m = 0.5 * (box.max_x_m - box.min_x_m);
    // A point outside the box, up to three half-widths from the agent.
    Vec2 q;
    do {
      q = Vec2(pose.x_m + rng.uniform(-3.0, 3.0) * half_m, pose.y_m + rng.uniform(-3.0, 3.0) * half_m);
    } while (q.x() >= box.min_x_m && q.x() <= box.max_x_m && q.y() >= box.min_y_m && q.y() <= box.max_y_m);
    ++outside_points;
    const double value = adf_value(p, pose, q);
    if (p.kind == AdfKind::polynomial) {
      assert_true(value == 0.0);
      assert_true(adf_sample(p, pose, q).gradient.isZero(0.0));
    } else {
      const double bound = p.amplitude * std::exp(-0.5 * p.window_sigmas * p.window_sigmas);
      if (!(value <= bound * (1.0 + 1e-12))) {
        print_error("value %.6g outside the window exceeds A·exp(-w²/2) = %.6g (kind %d, w %.3g)\n",
                    value, bound, static_cast<int>(p.kind), p.window_sigmas);
        fail();
      }
    }
  }
  assert_int_equal(outside_points, 2000);
}

// The polynomial is exactly zero with zero gradient outside ρ, equals A at the agent, and is C¹:
// its gradient magnitude 8Aδ/ρ·(1 − δ)(1 − δ/2)... → 0 as the distance ρ(1 − δ) → ρ.
void polynomial_has_compact_support_and_continuous_gradient(void** /*state*/) {
  const AdfParams p = polynomial(3.0, 2.0);
  Rng rng(801);
  for (int i = 0; i < 1000; ++i) {
    const Pose pose = rng.pose(-10.0, 10.0);
    const double dir = rng.angle();
    const Vec2 u(std::cos(dir), std::sin(dir));
    // Outside and on the circle: nothing.
    const Vec2 outside = pose.position() + rng.uniform(2.0, 10.0) * u;
    const AdfSample out = adf_sample(p, pose, outside);
    assert_true(out.value == 0.0 && out.gradient.isZero(0.0));
    assert_true(adf_value(p, pose, outside) == 0.0);
    // Just inside: value ~ A(2δ)² and gradient ~ 8Aδ/ρ, both vanishing with δ.
    const double delta = 1e-6;
    const AdfSample in = adf_sample(p, pose, pose.position() + 2.0 * (1.0 - delta) * u);
    assert_true(in.value > 0.0 && in.value <= 3.0 * 4.0 * delta * delta * 1.01);
    assert_true(in.gradient.norm() <= 8.0 * 3.0 * delta / 2.0 * 1.01);
    assert_true(in.gradient.norm() > 0.0);
    // The gradient pulls the ADF towards q: ∂d/∂p · (q − Sp) > 0 inside.
    assert_true(in.gradient.head<2>().dot(u) > 0.0);
  }
  assert_close(adf_value(p, Pose{4.0, -1.0, 2.0}, Vec2(4.0, -1.0)), 3.0, 0.0, 1e-15);
  const dfcov::Box box = adf_window(p, Pose{4.0, -1.0, 2.0});
  assert_close(box.max_x_m - box.min_x_m, 4.0, 1e-12, 0.0);  // the window is the disc's box
}

// (1.3)–(1.5): at the agent r1 = r2 = 0, so f_FOV = s(0)·s(0) = 1/4 exactly and the FoV ADF is
// A/4 there. The cone opens along the heading: far ahead f → 1, behind f → 0, symmetric
// about the heading axis.
void field_of_view_shape_conventions(void** /*state*/) {
  Rng rng(901);
  for (int i = 0; i < 500; ++i) {
    const AdfParams p = field_of_view(rng.uniform(0.5, 5.0), rng.uniform(1.0, 4.0), rng.uniform(0.5, 5.0),
                                      rng.uniform(0.2, 2.0 * kPi - 0.2));
    const Pose pose = rng.pose(-10.0, 10.0);
    assert_true(dfcov::ctrl::fov_shape(p, pose, pose.position()).value == 0.25);
    assert_close(adf_value(p, pose, pose.position()), p.amplitude / 4.0, 0.0, 1e-15);

    const Vec2 heading(std::cos(pose.theta_rad), std::sin(pose.theta_rad));
    const Vec2 left(-heading.y(), heading.x());
    const double ahead_m = 40.0 / p.fov_slope_per_m;  // k·r2·sin(φ/2) ≫ 1 for φ ≥ 0.2
    const double ahead = dfcov::ctrl::fov_shape(p, pose, pose.position() + ahead_m * heading).value;
    const double behind = dfcov::ctrl::fov_shape(p, pose, pose.position() - ahead_m * heading).value;
    if (p.fov_angle_rad < 2.0 * kPi - 0.5) {
      assert_true(ahead > 0.95);
      assert_true(behind < 0.05);
    }
    const double along = rng.uniform(-5.0, 5.0);
    const double side = rng.uniform(0.0, 5.0);
    const double on_left = dfcov::ctrl::fov_shape(p, pose, pose.position() + along * heading + side * left).value;
    const double on_right = dfcov::ctrl::fov_shape(p, pose, pose.position() + along * heading - side * left).value;
    assert_close(on_left, on_right, 1e-15, 1e-12);
  }
  // φ = π/2, k = 2: on the heading axis at 5 m, u1 = u2 = k·5·sin(π/4).
  const AdfParams p = field_of_view(3.0, 3.0, 2.0, kPi / 2.0);
  const double s = 1.0 / (1.0 + std::exp(-2.0 * 5.0 * std::sin(kPi / 4.0)));
  assert_close(dfcov::ctrl::fov_shape(p, Pose{0.0, 0.0, kPi / 2.0}, Vec2(0.0, 5.0)).value, s * s, 1e-15, 1e-12);
}

void validate_rejects_bad_parameters(void** /*state*/) {
  const double nan = std::nan("");
  const double inf = INFINITY;
  const AdfParams good_g = gaussian(3.0, 3.0, 2.0);
  const AdfParams good_f = field_of_view(3.0, 3.0, 2.0, kPi / 2.0);
  const AdfParams good_p = polynomial(3.0, 2.0);
  assert_status(dfcov::ctrl::validate(good_g), Status::ok);
  assert_status(dfcov::ctrl::validate(good_f), Status::ok);
  assert_status(dfcov::ctrl::validate(good_p), Status::ok);

  AdfParams p = good_g;
  p.sigma_x_m = nan;
  assert_status(dfcov::ctrl::validate(p), Status::not_finite);
  p = good_g;
  p.sigma_y_m = inf;
  assert_status(dfcov::ctrl::validate(p), Status::not_finite);
  p = good_g;
  p.amplitude = nan;
  assert_status(dfcov::ctrl::validate(p), Status::not_finite);
  p = good_g;
  p.sigma_x_m = -1.0;
  assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);
  p = good_g;
  p.sigma_y_m = 0.0;
  assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);
  // A σ whose 1/σ² or σ² overflows: the kernels' tables would hold NaN (a fuzzed neighbour
  // once sent σ = 1e-300).
  for (const double sigma : {1e-300, 1e-160, 1e160}) {
    p = good_g;
    p.sigma_y_m = sigma;
    assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);
    p = good_f;
    p.sigma_x_m = sigma;
    assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);
  }
  p = good_g;
  p.amplitude = 0.0;
  assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);
  p = good_g;
  p.amplitude = -3.0;
  assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);
  p = good_g;
  p.window_sigmas = 0.5;
  assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);
  p = good_g;
  p.window_sigmas = 11.0;
  assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);

  p = good_f;
  p.fov_slope_per_m = 0.0;
  assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);
  p = good_f;
  p.fov_angle_rad = 0.0;
  assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);
  p = good_f;
  p.fov_angle_rad = 2.0 * kPi + 0.01;
  assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);
  p = good_f;
  p.sigma_x_m = -3.0;
  assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);
  p = good_f;
  p.fov_angle_rad = nan;
  assert_status(dfcov::ctrl::validate(p), Status::not_finite);

  p = good_p;
  p.radius_m = 0.0;
  assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);
  p = good_p;
  p.radius_m = -2.0;
  assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);
  p = good_p;
  p.radius_m = nan;
  assert_status(dfcov::ctrl::validate(p), Status::not_finite);

  p = good_g;
  p.kind = static_cast<AdfKind>(7);
  assert_status(dfcov::ctrl::validate(p), Status::invalid_argument);
}

// Every row of kAdfRealFields, for every kind: its ends are taken or refused as the row says,
// and the next double beyond either end is refused. A kind that does not read the parameter
// takes any finite value of it.
void validate_applies_each_row_of_the_table(void** /*state*/) {
  const AdfParams good[] = {gaussian(2.0, 1.5, 0.7), field_of_view(3.0, 2.0, 4.0, kPi / 2.0), polynomial(3.0, 2.0)};
  std::size_t checked_ends = 0;
  for (const AdfParams& base : good) {
    const auto bit = dfcov::ctrl::adf_kind_bit(base.kind);
    for (const dfcov::ctrl::AdfRealField& row : dfcov::ctrl::kAdfRealFields) {
      AdfParams p = base;
      const auto with = [&](double v) {
        p.*row.member = v;
        return dfcov::ctrl::validate(p);
      };
      if ((row.kinds & bit) == 0) {
        assert_status(with(-1e300), Status::ok);
        continue;
      }
      assert_status(with(row.min), row.min_open ? Status::invalid_argument : Status::ok);
      assert_status(with(std::nextafter(row.min, -1e308)), Status::invalid_argument);
      assert_status(with(std::nextafter(row.min, 1e308)), Status::ok);
      assert_status(with(row.max), Status::ok);
      assert_status(with(std::nextafter(row.max, 1e308)), Status::invalid_argument);
      checked_ends += 2;
    }
  }
  assert_int_equal(checked_ends, 2 * (4 + 5 + 2));  // a Gaussian reads 4 rows, a field of view 5, a polynomial 2
}

// What validate accepts, the kernels can evaluate: at every corner of the ranges (each
// parameter at its smallest or largest accepted value), value and gradient are finite
// wherever they are taken, near the pose and at the window's corner.
void accepted_descriptors_give_finite_values(void** /*state*/) {
  const AdfParams good[] = {gaussian(2.0, 1.5, 0.7), field_of_view(3.0, 2.0, 4.0, kPi / 2.0), polynomial(3.0, 2.0)};
  constexpr std::size_t kRows = std::size(dfcov::ctrl::kAdfRealFields);
  std::size_t evaluated = 0;
  for (const AdfParams& base : good) {
    for (unsigned corner = 0; corner < (1u << kRows); ++corner) {
      AdfParams p = base;
      for (std::size_t k = 0; k < kRows; ++k) {
        const dfcov::ctrl::AdfRealField& row = dfcov::ctrl::kAdfRealFields[k];
        const double low = row.min_open ? std::nextafter(row.min, 1e308) : row.min;
        p.*row.member = (corner >> k & 1u) != 0 ? row.max : low;
      }
      assert_status(dfcov::ctrl::validate(p), Status::ok);
      const Pose pose{1.0, -2.0, 0.3};
      const dfcov::Box w = adf_window(p, pose);
      const Vec2 points[] = {Vec2(1.0, -2.0), Vec2(1.0 + 1e-7, -2.0 - 3e-7), Vec2(w.max_x_m, w.max_y_m),
                             Vec2(0.5 * (w.min_x_m + 1.0), -2.0)};
      for (const Vec2& q : points) {
        const AdfSample s = adf_sample(p, pose, q);
        assert_true(std::isfinite(s.value) && s.value >= 0.0 && s.value <= p.amplitude * (1.0 + 1e-12));
        assert_true(std::isfinite(s.gradient.x()) && std::isfinite(s.gradient.y()) && std::isfinite(s.gradient.z()));
        ++evaluated;
      }
      // The row kernels too (their tables once held NaN for σ = 1e-300), over a 20 m square.
      const dfcov::GridSpec grid{-9.0, -12.0, 0.5, 40, 40};
      const dfcov::ctrl::AdfRaster raster(dfcov::ctrl::prepare_adf(p, pose), grid, dfcov::CellWindow{0, 40, 0, 40});
      assert_true(raster.fits());
      std::array<double, 40> row_values{};
      for (std::int32_t row = raster.cells().row_begin; row < raster.cells().row_end; ++row) {
        raster.values(row, row_values.data());
        for (std::int32_t i = 0; i < raster.width(); ++i) {
          const double v = row_values[static_cast<std::size_t>(i)];
          assert_true(std::isfinite(v) && v >= 0.0 && v <= p.amplitude * (1.0 + 1e-9));
        }
      }
    }
  }
  assert_int_equal(evaluated, 3 * (1u << kRows) * 4);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(gaussian_isotropic_gradient_matches_finite_differences),
      cmocka_unit_test(gaussian_anisotropic_gradient_matches_finite_differences),
      cmocka_unit_test(field_of_view_gradient_matches_finite_differences),
      cmocka_unit_test(polynomial_gradient_matches_finite_differences),
      cmocka_unit_test(heading_invariance_is_reported_and_exact),
      cmocka_unit_test(gaussian_axes_follow_the_heading),
      cmocka_unit_test(window_contains_the_support),
      cmocka_unit_test(polynomial_has_compact_support_and_continuous_gradient),
      cmocka_unit_test(field_of_view_shape_conventions),
      cmocka_unit_test(validate_rejects_bad_parameters),
      cmocka_unit_test(validate_applies_each_row_of_the_table),
      cmocka_unit_test(accepted_descriptors_give_finite_values),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
