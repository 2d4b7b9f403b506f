// (f) Obstacles in process mode: three dfagents cover a 24 m × 16 m area with a static disc in
// their way and a second disc crossing it (scenarios/obstacles_small.toml, 25 s). The world plays
// each agent's proximity sensor from its true pose and sends its ProximityScan every step
// (20 Hz); the agents know the obstacles only through them (docs/processes.md).
//
// Asserted, from summary.json (the recorder's obstacle figures come from the true poses at every
// step, not only the logged ones): no agent ever came within r_o of an obstacle surface, and the
// closest came within R_o + 1 m of one (the obstacles really were in the way); every live agent
// was sent a scan at every step and its controller took in all but at most 2 % (best effort;
// measured: all); no controller error, no death; the reachable area is mostly covered.
#include <cmath>
#include <string>

#include "process_test_support.hpp"
#include "dfcov_test.hpp"  // last

namespace {

constexpr double kSafety_m = 0.5;         // the scenario's r_o
constexpr double kDetection_m = 1.5;      // its R_o
constexpr double kApproachMargin_m = 1.0;  // the closest approach is within R_o + this
constexpr double kScansUsedMin = 0.98;    // share of the scans sent that each controller took in
constexpr double kCoveredReachableMin = 0.6;
const char* const kIds[] = {"1", "2", "3"};

void agents_avoid_what_they_sense_over_dds(void** /*state*/) {
  const std::string dir = dfcov::test::fresh_out_dir("obstacles");
  assert_int_equal(dfcov::test::run_dfsim(dfcov::test::scenario_path("obstacles_small.toml"), dir, "processes"), 0);
  const nlohmann::json s = dfcov::test::read_summary(dir);
  assert_true(s.is_object());
  const long steps = s["steps"].get<long>();
  std::printf("wall %.1f s for %ld steps (real-time factor %.3f)\n", s["wall_time_s"].get<double>(), steps,
              s["real_time_factor"].get<double>());

  const nlohmann::json& o = s["obstacles"];
  assert_true(o.is_object());
  assert_int_equal(o["count"].get<int>(), 2);
  assert_int_equal(o["moving"].get<int>(), 1);
  assert_true(o["safety_m"].get<double>() == kSafety_m);
  const double closest_m = o["min_distance"].get<double>();
  const double covered = s["final"]["covered_fraction"].get<double>();
  std::printf("closest approach %.3f m, agent-steps within r_o %lld, covered %.3f, reachable covered %.3f\n",
              closest_m, o["collision_agent_steps"].get<long long>(), covered,
              o["final"]["covered_fraction_reachable"].get<double>());
  assert_true(closest_m > kSafety_m);
  assert_true(closest_m < kDetection_m + kApproachMargin_m);
  assert_int_equal(o["collision_agent_steps"].get<long long>(), 0);
  assert_true(o["final"]["covered_fraction_reachable"].get<double>() > kCoveredReachableMin);

  for (const char* id : kIds) {
    const nlohmann::json& a = s["processes"]["agents"][id];
    const long long sent = a["scans"]["sent"].get<long long>();
    const long long used = a["scans"]["used"].get<long long>();
    std::printf("agent %s: scans sent %lld, used %lld, controller errors %lld\n", id, sent, used,
                s["controller_errors"][id].get<long long>());
    assert_false(a["dead"].get<bool>());
    assert_int_equal(a["steps_done"].get<long>(), steps);
    // 20 Hz at 50 ms: one scan per step, from step 1 (step 0 has no tick).
    assert_int_equal(sent, steps);
    assert_true(used <= sent);
    assert_true(static_cast<double>(used) >= kScansUsedMin * static_cast<double>(sent));
    assert_int_equal(s["controller_errors"][id].get<long long>(), 0);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(agents_avoid_what_they_sense_over_dds)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
