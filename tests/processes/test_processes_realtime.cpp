// (d) Real-time mode: the world keeps the wall-clock pace and every dfagent ticks on its own
// monotonic timer (no StepDone, no lockstep), its set-points reaching the emulated drives over
// CAN as on a robot. tests/processes/scenarios/realtime_small.toml: two agents, 6 s on a 20 m square, chosen so
// that user-mode Linux keeps up with real time on a 2-core machine (see docs/benchmarks.md).
//
// Checked: the run ends, nobody died, every drive ran the whole time without an error or a
// watchdog trip (a late agent would trip its drives' 0.25 s watchdog), the team deployed
// (ξ/ξ0 fell) and ended within ±0.10 of the in-process run (wider than lockstep's ±0.05: the
// agents' ticks fall where the wall clock puts them), and no pair came closer than r.
#include <cmath>

#include "process_test_support.hpp"
#include "dfcov_test.hpp"  // last

namespace {

constexpr double kXiNormTolerance = 0.10;
constexpr double kSafetyRadius_m = 0.5;

void realtime_mode_deploys_without_tripping_a_watchdog(void** /*state*/) {
  const std::string scenario = dfcov::test::scenario_path("realtime_small.toml");
  const std::string in_dir = dfcov::test::fresh_out_dir("realtime-in");
  const std::string rt_dir = dfcov::test::fresh_out_dir("realtime-rt");
  assert_int_equal(dfcov::test::run_dfsim(scenario, in_dir, "in-process"), 0);
  assert_int_equal(dfcov::test::run_dfsim(scenario, rt_dir, "processes", {"--realtime"}), 0);
  const nlohmann::json in = dfcov::test::read_summary(in_dir);
  const nlohmann::json rt = dfcov::test::read_summary(rt_dir);
  assert_true(in.is_object());
  assert_true(rt.is_object());
  assert_string_equal(rt["mode"].get<std::string>().c_str(), "processes");
  assert_int_equal(rt["steps"].get<long>(), in["steps"].get<long>());

  const double xi_in = in["final"]["xi_norm"].get<double>();
  const double xi_rt = rt["final"]["xi_norm"].get<double>();
  const double rtf = rt["real_time_factor"].get<double>();
  std::printf("final xi/xi0: in-process %.4f, real time %.4f (difference %.4f); real-time factor %.3f\n", xi_in, xi_rt,
              xi_rt - xi_in, rtf);
  assert_true(xi_rt < 0.95);
  assert_true(std::fabs(xi_rt - xi_in) <= kXiNormTolerance);
  assert_true(rt["run"]["min_pair_distance"].get<double>() >= kSafetyRadius_m);
  assert_int_equal(rt["run"]["max_collisions"].get<long>(), 0);
  for (const auto& [id, agent] : rt["processes"]["agents"].items()) {
    std::printf("agent %s: dead %d, watchdog trips %ld\n", id.c_str(), agent["dead"].get<bool>() ? 1 : 0,
                agent["watchdog_trips"].get<long>());
    assert_false(agent["dead"].get<bool>());
    assert_int_equal(agent["watchdog_trips"].get<long>(), 0);
    for (const auto& drive : agent["drives"]) assert_int_equal(drive["axis_error"].get<long>(), 0);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(realtime_mode_deploys_without_tripping_a_watchdog)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
