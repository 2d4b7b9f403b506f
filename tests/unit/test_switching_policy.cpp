// The local switching policy of §2.3 (switching_policy.hpp), one rule at a time through
// decide_switch(): safety first, local deadlock, recovery, hysteresis between the two
// thresholds, successive and replaced waypoints, the idle recheck; then validate() and
// mode_name(). Pure logic: every comparison is exact.
#include <cmath>
#include <cstring>
#include <limits>

#include "dfcov/controller/decide/switching_policy.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Status;
using dfcov::ctrl::decide_switch;
using dfcov::ctrl::Mode;
using dfcov::ctrl::Switch;
using dfcov::ctrl::SwitchingInput;
using dfcov::ctrl::SwitchingParams;

constexpr Mode kModes[] = {Mode::coverage, Mode::stopped, Mode::waypoint, Mode::idle};

// Defaults: stall 0.5, recover 2.0.
SwitchingParams params() { return SwitchingParams{}; }

SwitchingInput input(Mode mode, double gradient) {
  SwitchingInput in;
  in.mode = mode;
  in.gradient_norm = gradient;
  return in;
}

void check_switch(Switch actual, Switch expected, const char* what, const char* file, int line) {
  if (actual == expected) return;
  print_error("%s: decide_switch gave %d, expected %d\n", what, static_cast<int>(actual),
              static_cast<int>(expected));
  _fail(file, line);
}
#define assert_switch(actual, expected, what) check_switch((actual), (expected), (what), __FILE__, __LINE__)

void crowded_agents_never_switch(void** /*state*/) {
  const SwitchingParams p = params();
  const double gradients[] = {0.0, 0.25, 1.0, 5.0, 1e6};
  for (Mode mode : kModes) {
    for (double g : gradients) {
      for (int flags = 0; flags < 8; ++flags) {
        SwitchingInput in = input(mode, g);
        in.crowded = true;
        in.waypoint_reached = (flags & 1) != 0;
        in.waypoint_covered = (flags & 2) != 0;
        in.recheck_due = (flags & 4) != 0;
        if (decide_switch(p, in) != Switch::stay) {
          print_error("mode %s, gradient %g, flags %d: crowded agent switched\n", dfcov::ctrl::mode_name(mode), g,
                      flags);
          fail();
        }
      }
    }
  }
}

void deadlock_in_coverage_looks_for_a_waypoint(void** /*state*/) {
  const SwitchingParams p = params();
  assert_switch(decide_switch(p, input(Mode::coverage, 0.0)), Switch::find_waypoint, "zero gradient");
  assert_switch(decide_switch(p, input(Mode::coverage, 0.49)), Switch::find_waypoint, "just below stall");
  // The flags of other modes do not matter in coverage mode.
  SwitchingInput in = input(Mode::coverage, 0.1);
  in.waypoint_reached = in.waypoint_covered = in.recheck_due = true;
  assert_switch(decide_switch(p, in), Switch::find_waypoint, "stalled with flags");
  // A clear gradient keeps covering.
  assert_switch(decide_switch(p, input(Mode::coverage, 3.0)), Switch::stay, "descending");
  // The threshold is strict: exactly stall is not a deadlock.
  assert_switch(decide_switch(p, input(Mode::coverage, p.stall_gradient)), Switch::stay, "at stall");
}

void a_clear_gradient_recovers_coverage(void** /*state*/) {
  const SwitchingParams p = params();
  for (Mode mode : {Mode::waypoint, Mode::idle}) {
    assert_switch(decide_switch(p, input(mode, 2.01)), Switch::to_coverage, dfcov::ctrl::mode_name(mode));
    assert_switch(decide_switch(p, input(mode, 100.0)), Switch::to_coverage, dfcov::ctrl::mode_name(mode));
    // Recovery wins over a reached/covered waypoint or a due recheck.
    SwitchingInput in = input(mode, 10.0);
    in.waypoint_reached = in.waypoint_covered = in.recheck_due = true;
    assert_switch(decide_switch(p, in), Switch::to_coverage, "recovery beats the other rules");
    // Strict: exactly recover does not recover.
    assert_switch(decide_switch(p, input(mode, p.recover_gradient)), Switch::stay, "at recover");
  }
  // A stopped agent (no mission before) starts covering.
  assert_switch(decide_switch(p, input(Mode::stopped, 0.0)), Switch::to_coverage, "stopped");
}

void between_the_thresholds_nothing_changes(void** /*state*/) {
  const SwitchingParams p = params();
  const double between[] = {0.5, 0.51, 1.0, 1.99, 2.0};
  for (double g : between) {
    assert_switch(decide_switch(p, input(Mode::waypoint, g)), Switch::stay, "waypoint, hysteresis band");
    assert_switch(decide_switch(p, input(Mode::idle, g)), Switch::stay, "idle, hysteresis band");
    if (g > p.stall_gradient) {
      assert_switch(decide_switch(p, input(Mode::coverage, g)), Switch::stay, "coverage, hysteresis band");
    }
  }
  // Below stall a waypoint agent keeps its waypoint too (no reason to search again).
  assert_switch(decide_switch(p, input(Mode::waypoint, 0.0)), Switch::stay, "waypoint, stalled");
}

void a_reached_waypoint_is_followed_by_the_next(void** /*state*/) {
  const SwitchingParams p = params();
  for (double g : {0.0, 1.0, 2.0}) {
    SwitchingInput in = input(Mode::waypoint, g);
    in.waypoint_reached = true;
    assert_switch(decide_switch(p, in), Switch::find_waypoint, "reached");
  }
}

void a_covered_waypoint_is_replaced(void** /*state*/) {
  const SwitchingParams p = params();
  for (double g : {0.0, 1.0, 2.0}) {
    SwitchingInput in = input(Mode::waypoint, g);
    in.waypoint_covered = true;
    assert_switch(decide_switch(p, in), Switch::find_waypoint, "covered");
  }
  // recheck_due is an idle flag: a waypoint agent ignores it.
  SwitchingInput in = input(Mode::waypoint, 1.0);
  in.recheck_due = true;
  assert_switch(decide_switch(p, in), Switch::stay, "waypoint ignores recheck");
}

void an_idle_agent_looks_again_when_due(void** /*state*/) {
  const SwitchingParams p = params();
  SwitchingInput in = input(Mode::idle, 0.0);
  assert_switch(decide_switch(p, in), Switch::stay, "idle, not due");
  in.recheck_due = true;
  assert_switch(decide_switch(p, in), Switch::find_waypoint, "idle, due");
  in.gradient_norm = 1.5;
  assert_switch(decide_switch(p, in), Switch::find_waypoint, "idle, due, hysteresis band");
  // Waypoint flags mean nothing to an idle agent.
  in = input(Mode::idle, 0.0);
  in.waypoint_reached = in.waypoint_covered = true;
  assert_switch(decide_switch(p, in), Switch::stay, "idle ignores waypoint flags");
}

void validate_rejects_bad_parameters(void** /*state*/) {
  assert_status(validate(params()), Status::ok);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  SwitchingParams p = params();
  p.recover_gradient = p.stall_gradient;
  assert_status(validate(p), Status::invalid_argument);
  p.recover_gradient = p.stall_gradient - 0.1;
  assert_status(validate(p), Status::invalid_argument);

  p = params();
  p.uncovered_share = 1.0;
  assert_status(validate(p), Status::invalid_argument);
  p.uncovered_share = 1.5;
  assert_status(validate(p), Status::invalid_argument);
  p.uncovered_share = 0.999;
  assert_status(validate(p), Status::ok);

  p = params();
  p.reach_m = 0.0;
  assert_status(validate(p), Status::invalid_argument);

  // Every field: NaN and ∞ are not finite, a negative is invalid.
  double SwitchingParams::*fields[] = {&SwitchingParams::stall_gradient,    &SwitchingParams::recover_gradient,
                                       &SwitchingParams::reach_m,           &SwitchingParams::uncovered_share,
                                       &SwitchingParams::claim_exclusion_m, &SwitchingParams::claim_timeout_s,
                                       &SwitchingParams::idle_recheck_s};
  for (auto field : fields) {
    p = params();
    p.*field = nan;
    assert_status(validate(p), Status::not_finite);
    p.*field = inf;
    assert_status(validate(p), Status::not_finite);
    p.*field = -1.0;
    assert_status(validate(p), Status::invalid_argument);
  }
}

void mode_names_are_distinct(void** /*state*/) {
  for (Mode a : kModes) {
    const char* name = dfcov::ctrl::mode_name(a);
    assert_non_null(name);
    assert_true(std::strlen(name) > 0);
    for (Mode b : kModes) {
      if (a != b) assert_true(std::strcmp(name, dfcov::ctrl::mode_name(b)) != 0);
    }
  }
  assert_string_equal(dfcov::ctrl::mode_name(Mode::waypoint), "waypoint");
  assert_string_equal(dfcov::ctrl::mode_name(Mode::idle), "idle");
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(crowded_agents_never_switch),
      cmocka_unit_test(deadlock_in_coverage_looks_for_a_waypoint),
      cmocka_unit_test(a_clear_gradient_recovers_coverage),
      cmocka_unit_test(between_the_thresholds_nothing_changes),
      cmocka_unit_test(a_reached_waypoint_is_followed_by_the_next),
      cmocka_unit_test(a_covered_waypoint_is_replaced),
      cmocka_unit_test(an_idle_agent_looks_again_when_due),
      cmocka_unit_test(validate_rejects_bad_parameters),
      cmocka_unit_test(mode_names_are_distinct),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
