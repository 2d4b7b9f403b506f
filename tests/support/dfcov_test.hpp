#pragma once
// Shared helpers of the unit tests: the CMocka includes in the order CMocka needs, a seeded
// deterministic random generator (every run draws the same numbers, so a failure is
// reproducible), central finite differences, and closeness assertions that print both values.
//
// Plain standard C++ and CMocka only: the tests also run cross-built under qemu.
//
// Include this header LAST in a test file: cmocka.h defines function-like macros with common
// names (fail(), skip(), ...) that break C++ headers included after it (std::basic_ios::fail).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "dfcov/common/geometry.hpp"
#include "dfcov/common/status.hpp"

// CMocka needs these four before its own header. Debian's CMocka 1.1.5 header has no
// extern "C" guard of its own, so C++ must add one or every cmocka call fails to link.
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
extern "C" {
#include <cmocka.h>
}

namespace dfcov::test {

// splitmix64 seeding + xoshiro256**: small, fast, identical on every platform.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    for (std::uint64_t& word : state_) {
      seed += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      word = z ^ (z >> 31);
    }
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 53 random bits.
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  // Uniform integer in [lo, hi].
  int integer(int lo, int hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1u;
    return lo + static_cast<int>(next() % span);
  }
  bool chance(double probability) { return unit() < probability; }
  double angle() { return uniform(-kPi, kPi); }
  // Standard normal (Box–Muller; the second value is thrown away for simplicity).
  double normal() {
    const double u1 = 1.0 - unit();  // (0, 1]
    const double u2 = unit();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }
  Pose pose(double lo_m, double hi_m) { return Pose{uniform(lo_m, hi_m), uniform(lo_m, hi_m), angle()}; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t state_[4]{};
};

// (f(x + h) − f(x − h)) / 2h: error O(h²·f''') + O(ε·|f|/h). The divisor is the step as it
// is actually represented, (x + h) − (x − h), not 2h: when h ≪ |x| the rounding of x ± h
// would otherwise add a relative error of ε·|x|/h to the result.
template <typename F>
double central_difference(F&& f, double x, double h) {
  const double plus = x + h;
  const double minus = x - h;
  return (f(plus) - f(minus)) / (plus - minus);
}

// Fourth-order central difference [8(f(x+h) − f(x−h)) − (f(x+2h) − f(x−2h))]/12h: error
// O(h⁴·f⁽⁵⁾) + O(ε·|f|/h), so a larger h keeps rounding small when |f| is large. Use a step
// h ≫ ε·|x| (the stencil points are taken as exact).
template <typename F>
double central_difference4(F&& f, double x, double h) {
  return (8.0 * (f(x + h) - f(x - h)) - (f(x + 2.0 * h) - f(x - 2.0 * h))) / (12.0 * h);
}

// Central differences of a scalar function of a pose in x, y (step h_m) and θ (step h_rad);
// `order` 2 or 4 selects the stencil.
template <typename F>
Vec3 pose_gradient_fd(F&& f, const Pose& pose, double h_m, double h_rad, int order = 2) {
  auto diff = [order](auto&& g, double x, double h) {
    return order == 4 ? central_difference4(g, x, h) : central_difference(g, x, h);
  };
  Vec3 g;
  g.x() = diff([&](double v) { Pose p = pose; p.x_m = v; return f(p); }, pose.x_m, h_m);
  g.y() = diff([&](double v) { Pose p = pose; p.y_m = v; return f(p); }, pose.y_m, h_m);
  g.z() = diff([&](double v) { Pose p = pose; p.theta_rad = v; return f(p); }, pose.theta_rad, h_rad);
  return g;
}

// Central differences of a scalar function of a planar position (step h_m).
template <typename F>
Vec2 position_gradient_fd(F&& f, const Vec2& q, double h_m) {
  Vec2 g;
  g.x() = central_difference([&](double v) { return f(Vec2(v, q.y())); }, q.x(), h_m);
  g.y() = central_difference([&](double v) { return f(Vec2(q.x(), v)); }, q.y(), h_m);
  return g;
}

// |actual − expected| ≤ abs_tol + rel_tol·|expected|; NaN never passes.
inline bool is_close(double actual, double expected, double abs_tol, double rel_tol) {
  const double error = std::fabs(actual - expected);
  return error <= abs_tol + rel_tol * std::fabs(expected);  // false for NaN
}

inline void check_close(double actual, double expected, double abs_tol, double rel_tol,
                        const char* actual_text, const char* expected_text, const char* file,
                        int line) {
  if (is_close(actual, expected, abs_tol, rel_tol)) return;
  print_error("%s = %.17g is not close to %s = %.17g: |difference| = %.3g > %.3g (abs %.3g + rel %.3g)\n",
              actual_text, actual, expected_text, expected, std::fabs(actual - expected),
              abs_tol + rel_tol * std::fabs(expected), abs_tol, rel_tol);
  _fail(file, line);
}

// Vectors: ‖actual − expected‖∞ ≤ abs_tol + rel_tol·‖expected‖₂ (one scale for every
// component, so a small component is not held to a tighter relative bound than the vector).
template <typename A, typename E>
bool vec_is_close(const Eigen::MatrixBase<A>& actual, const Eigen::MatrixBase<E>& expected,
                  double abs_tol, double rel_tol) {
  const double error = (actual - expected).template lpNorm<Eigen::Infinity>();
  return error <= abs_tol + rel_tol * expected.norm();  // false for NaN
}

template <typename A, typename E>
void check_vec_close(const Eigen::MatrixBase<A>& actual, const Eigen::MatrixBase<E>& expected,
                     double abs_tol, double rel_tol, const char* actual_text,
                     const char* expected_text, const char* file, int line) {
  if (vec_is_close(actual, expected, abs_tol, rel_tol)) return;
  char a[160];
  char e[160];
  int na = 0;
  int ne = 0;
  for (int i = 0; i < actual.size(); ++i) {
    na += std::snprintf(a + na, sizeof a - static_cast<std::size_t>(na), "%s%.17g", i ? ", " : "", actual[i]);
    ne += std::snprintf(e + ne, sizeof e - static_cast<std::size_t>(ne), "%s%.17g", i ? ", " : "", expected[i]);
  }
  print_error("%s = [%s] is not close to %s = [%s]: max |difference| = %.3g > %.3g (abs %.3g + rel %.3g·%.3g)\n",
              actual_text, a, expected_text, e,
              (actual - expected).template lpNorm<Eigen::Infinity>(),
              abs_tol + rel_tol * expected.norm(), abs_tol, rel_tol, expected.norm());
  _fail(file, line);
}

inline void check_status(Status actual, Status expected, const char* text, const char* file,
                         int line) {
  if (actual == expected) return;
  print_error("%s returned '%s', expected '%s'\n", text, status_name(actual), status_name(expected));
  _fail(file, line);
}

}  // namespace dfcov::test

#define assert_close(actual, expected, abs_tol, rel_tol)                                      \
  ::dfcov::test::check_close((actual), (expected), (abs_tol), (rel_tol), #actual, #expected, \
                             __FILE__, __LINE__)
#define assert_vec_close(actual, expected, abs_tol, rel_tol)                                      \
  ::dfcov::test::check_vec_close((actual), (expected), (abs_tol), (rel_tol), #actual, #expected, \
                                 __FILE__, __LINE__)
#define assert_status(call, expected) \
  ::dfcov::test::check_status((call), (expected), #call, __FILE__, __LINE__)
