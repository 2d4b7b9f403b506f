// Robots with mass in process mode (docs/processes.md, "Robots with mass"): two double
// integrators on mecanum bases and a dynamic unicycle on a differential one, each a dfagent
// whose drives run in torque mode on its own vcan bus. The world's plant turns the torques the
// emulated drives apply into the true body's motion (a heavier body than the controller models,
// with friction) and hands the wheels' motion back to the drives' encoders.
//
// Checked: ξ falls, and about as far as the in-process run's (whose plant integrates the
// controller's force and torque directly); no pair ever within r; every robot moves; every drive
// spent the run in closed-loop torque control, without an error, and the torques the plant took
// from them are real and within the drives' limit. Ideal actuation refuses them.
#include <cmath>
#include <fstream>
#include <string>
#include <map>

#include "process_test_support.hpp"
#include "dfcov_test.hpp"  // last

namespace {

constexpr double kSafetyRadius_m = 0.5;
constexpr double kXiNormTolerance = 0.05;
constexpr double kDuration_s = 6.0;
// drift_small.toml: the model's force and torque bounds, m·min(a, F/m) = 10·min(2, 2.5) and
// J·min(α, τ/J) = 0.5·min(4, 6); the bases of agent_file.cpp (r = 0.05 m, track 0.3 m, a + b =
// 0.3 m), its 50 % margin and the plant's drive limit 25 % above it.
constexpr double kForce_n = 20.0;
constexpr double kTorque_nm = 2.0;
constexpr double kWheelRadius_m = 0.05;
const double kMecanumDriveLimit_nm = 1.25 * 1.5 * kWheelRadius_m / 4.0 * (std::sqrt(2.0) * kForce_n + kTorque_nm / 0.3);
const double kDifferentialDriveLimit_nm = 1.25 * 1.5 * kWheelRadius_m / 2.0 * (kForce_n + 2.0 * kTorque_nm / 0.3);

void robots_with_mass_run_through_torque_drives(void** /*state*/) {
  const std::string scenario = dfcov::test::scenario_path("drift_small.toml");
  const std::string in_dir = dfcov::test::fresh_out_dir("drift-in");
  const std::string pr_dir = dfcov::test::fresh_out_dir("drift-pr");
  assert_int_equal(dfcov::test::run_dfsim(scenario, in_dir, "in-process"), 0);
  assert_int_equal(dfcov::test::run_dfsim(scenario, pr_dir, "processes"), 0);
  const nlohmann::json in = dfcov::test::read_summary(in_dir);
  const nlohmann::json pr = dfcov::test::read_summary(pr_dir);
  assert_true(in.is_object());
  assert_true(pr.is_object());
  assert_string_equal(pr["mode"].get<std::string>().c_str(), "processes");
  assert_string_equal(pr["processes"]["actuation"].get<std::string>().c_str(), "drives");
  const long steps = pr["steps"].get<long>();
  assert_int_equal(steps, in["steps"].get<long>());

  const double xi_in = in["final"]["xi_norm"].get<double>();
  const double xi_pr = pr["final"]["xi_norm"].get<double>();
  std::printf("final xi/xi0: in-process %.4f, processes %.4f (difference %.4f)\n", xi_in, xi_pr, xi_pr - xi_in);
  assert_true(xi_pr < 0.95);
  assert_true(std::fabs(xi_pr - xi_in) <= kXiNormTolerance);
  std::printf("min pair distance: in-process %.3f m, processes %.3f m\n", in["run"]["min_pair_distance"].get<double>(),
              pr["run"]["min_pair_distance"].get<double>());
  assert_true(pr["run"]["min_pair_distance"].get<double>() >= kSafetyRadius_m);
  assert_int_equal(pr["run"]["max_collisions"].get<long>(), 0);
  // E_i from the prices the agents sent with their StepDone (docs/framework.md §15): the same
  // law on a team that moves alike spends alike, within the drives' lag.
  const double energy_in = in["energy"]["final"]["total"].get<double>();
  const double energy_pr = pr["energy"]["final"]["total"].get<double>();
  std::printf("team energy: in-process %.4f, processes %.4f\n", energy_in, energy_pr);
  assert_true(energy_in > 0.0);
  assert_true(std::fabs(energy_pr - energy_in) <= 0.3 * energy_in);  // 10 % when written

  for (const auto& [id, agent] : pr["processes"]["agents"].items()) {
    assert_false(agent["dead"].get<bool>());
    assert_int_equal(agent["steps_done"].get<long>(), steps);
    assert_true(agent["torque_mode"].get<bool>());
    const bool unicycle = id == "3";
    assert_int_equal(agent["drives"].size(), unicycle ? 2 : 4);
    const double peak_nm = agent["peak_wheel_torque_nm"].get<double>();
    const double limit_nm = unicycle ? kDifferentialDriveLimit_nm : kMecanumDriveLimit_nm;
    std::printf("agent %s: peak wheel torque %.3f N·m (drive limit %.3f)\n", id.c_str(), peak_nm, limit_nm);
    assert_true(peak_nm > 0.05);
    assert_true(peak_nm <= limit_nm * (1.0 + 1e-9));
    for (const auto& drive : agent["drives"]) {
      assert_int_equal(drive["axis_error"].get<long>(), 0);
      // In closed-loop torque control from bring-up (a few heartbeats) to the end.
      const double torque_s = drive["torque_control_s"].get<double>();
      std::printf("  node %ld: %.2f s in torque control\n", drive["node"].get<long>(), torque_s);
      assert_true(torque_s >= 0.8 * kDuration_s);
    }
  }

  // Every robot moved: from its start to its end, at least half a metre.
  const std::map<std::string, double> moved = dfcov::test::start_to_end_m(pr_dir);
  assert_int_equal(moved.size(), 3);
  for (const auto& [id, moved_m] : moved) {
    std::printf("agent %s moved %.3f m\n", id.c_str(), moved_m);
    assert_true(moved_m > 0.5);
  }
}

// Ideal actuation cannot run them yet (docs/processes.md, "Robots with mass"): refused before
// any agent starts, saying why.
void ideal_actuation_refuses_robots_with_mass(void** /*state*/) {
  const std::string dir = dfcov::test::fresh_out_dir("drift-ideal");
  assert_true(dfcov::test::run_dfsim(dfcov::test::scenario_path("drift_small.toml"), dir, "processes",
                                     {"--actuation", "ideal"}) != 0);
  std::ifstream in(dir + "/dfsim.log");
  bool says_why = false;
  for (std::string line; std::getline(in, line);) says_why = says_why || line.find("first-order robots only") != std::string::npos;
  assert_true(says_why);
  assert_false(dfcov::test::read_summary(dir).is_object());
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(robots_with_mass_run_through_torque_drives),
                                     cmocka_unit_test(ideal_actuation_refuses_robots_with_mass)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
