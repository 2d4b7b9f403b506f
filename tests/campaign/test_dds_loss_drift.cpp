// DDS message loss in process mode for robots with mass (docs/faults.md): drift_small (two double
// integrators on mecanum bases, a dynamic unicycle on a differential one, one starting at speed
// towards another) with every agent's drives emulated in torque mode on its own vcan bus, and
// Cyclone dropping 20 % of the datagrams every process sends (cyclonedds-lossy-fast-repair.xml,
// which dfsim hands to the agents). test_dds_loss covers first-order robots only: ideal actuation
// refuses robots with mass, so this one runs under scripts/run-with-vcan.sh.
//
// A lost motion-capture fix (best effort) leaves the agent on its wheel odometry for that tick,
// a lost neighbour pose leaves its safety guard on an older one, and a lost SimClock or StepDone
// (reliable) holds lockstep until it is repaired, which must not trip a drive's watchdog.
// Checked against the loss-free in-process run of the same scenario: the deployment settles as
// far (ξ/ξ0), no pair within r at any step or between steps, nobody dies or misses a step, every
// drive spent the run in closed-loop torque control without an error (the emulator's view and
// the firmware's), every robot moved, and about a fifth of each agent's fixes never arrived.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "process_test_support.hpp"
#include "run_figures.hpp"
#include "dfcov_test.hpp"  // last

namespace {

constexpr double kSafetyRadius_m = 0.5;
// 12 s instead of the scenario's 6: the deployment has come to rest by then (in-process ξ/ξ0
// 0.8411 at 6 s, 0.8082 at 12 s, 0.8067 at 30 s), so the task's completing can be checked as
// "comes to the same rest as without loss", not only "is as far along at one instant".
constexpr double kDuration_s = 12.0;
constexpr long kSteps = 240;  // kDuration_s / 0.05 s
// ξ/ξ0 of process mode minus the in-process run's, at every logged step: the drives' lag and the
// heavier true body keep process mode up to 0.0099 behind in the transient (t = 1.55 s), loss or
// none (loss-free 0.0099, six runs at 20 % 0.0098–0.0099); at the end +0.0002 loss-free, +0.0002
// to +0.0003 at 20 %. ξ/ξ0 falls 0.024–0.043 a second over the first 3 s, so half a second's
// stall there adds 0.012–0.02 to that lag and leaves the 0.02 band; the end must be within 0.005
// of where the loss-free team comes to rest.
constexpr double kXiCurveTolerance = 0.02;
constexpr double kXiFinalTolerance = 0.005;
// The closest approach is the start encounter (agent 2 at 0.5 m/s towards agent 1, 1.2 m away):
// 1.1631 m at 0.15 s in-process, 1.0713 m at 0.35 s in process mode loss-free and at 20 % alike
// (the drives' lag). Beyond r, the guard must keep the pair about as far apart under loss.
constexpr double kClosestPairSlack_m = 0.15;
// Bring-up of the drives took 0.10 s of every run (11.9 s of 12 in torque control); a drive
// that leaves closed-loop torque control for more than four periods besides fails.
constexpr double kTorqueControlSlack_s = 0.3;
// AxisState::closed_loop and ControlMode::torque of the ODrive protocol (summary.json drives[]).
constexpr long kAxisStateClosedLoop = 8;
constexpr long kControlModeTorque = 1;
// drive::AxisState of the firmware's drivers in the agent's end line (faulted, estopped).
constexpr long kDriverFaulted = 3;
constexpr long kDriverEstopped = 4;

// The value of `key=` in the "dfagent N end: ..." line of an agent's log; -1 when absent.
long end_value(const std::string& line, const char* key) {
  const std::string needle = std::string(" ") + key + "=";
  const std::size_t at = line.find(needle);
  return at == std::string::npos ? -1 : std::strtol(line.c_str() + at + needle.size(), nullptr, 10);
}

std::string end_line(const std::string& out_dir, const std::string& id) {
  std::ifstream in(out_dir + "/agents/agent_" + id + ".log");
  std::string last;
  for (std::string line; std::getline(in, line);) {
    if (line.find(" end: ") != std::string::npos) last = line;
  }
  return last;
}

// The firmware's own view of its drives at the end, "drives=node:state/fault_reason,...": false
// (and why, printed) when one faulted, was e-stopped or gave a fault reason.
bool firmware_drives_clean(const std::string& id, const std::string& line, std::size_t expected_drives) {
  const std::size_t at = line.find(" drives=");
  if (at == std::string::npos) {
    std::printf("agent %s: no drives= in its end line\n", id.c_str());
    return false;
  }
  std::stringstream list(line.substr(at + 8, line.find(' ', at + 8) - (at + 8)));
  std::size_t drives = 0;
  for (std::string item; std::getline(list, item, ',');) {
    unsigned node = 0, state = 0, reason = 0;
    if (std::sscanf(item.c_str(), "%u:%u/%u", &node, &state, &reason) != 3) {
      std::printf("agent %s: drive entry '%s' unreadable\n", id.c_str(), item.c_str());
      return false;
    }
    if (state == kDriverFaulted || state == kDriverEstopped || reason != 0) {
      std::printf("agent %s: drive node %u ended in state %u, fault reason %u\n", id.c_str(), node, state, reason);
      return false;
    }
    ++drives;
  }
  return drives == expected_drives;
}

void robots_with_mass_deploy_under_20_percent_loss(void** /*state*/) {
  const std::string scenario = dfcov::test::scenario_path("drift_small.toml");
  const std::vector<std::string> duration = {"--set", "time.duration_s=" + std::to_string(kDuration_s)};
  // The reference: no DDS at all, so no loss, and the plant integrates the commands directly.
  const std::string in_dir = dfcov::test::fresh_out_dir("loss-drift-in");
  assert_int_equal(dfcov::test::run_dfsim(scenario, in_dir, "in-process", duration), 0);
  const std::string uri = std::string("file://") + DFCOV_CAMPAIGN_DIR + "/cyclonedds-lossy-fast-repair.xml";
  assert_int_equal(setenv("CYCLONEDDS_URI", uri.c_str(), 1), 0);
  const std::string pr_dir = dfcov::test::fresh_out_dir("loss-drift-pr");
  assert_int_equal(dfcov::test::run_dfsim(scenario, pr_dir, "processes", duration), 0);

  const nlohmann::json in = dfcov::test::read_summary(in_dir);
  const nlohmann::json pr = dfcov::test::read_summary(pr_dir);
  assert_true(in.is_object());
  assert_true(pr.is_object());
  assert_string_equal(pr["mode"].get<std::string>().c_str(), "processes");
  assert_string_equal(pr["processes"]["actuation"].get<std::string>().c_str(), "drives");
  assert_int_equal(in["steps"].get<long>(), kSteps);
  assert_int_equal(pr["steps"].get<long>(), kSteps);

  const dfcov::campaign::RunFigures f = dfcov::campaign::read_run_figures(pr_dir);
  if (!f.error.empty()) fail_msg("%s", f.error.c_str());
  assert_int_equal(f.rows, kSteps + 1);  // every step logged: the closest pair of every step
  const double xi_in = in["final"]["xi_norm"].get<double>();
  std::printf("%ld steps in %.1f s wall; final xi/xi0: in-process %.4f, processes under loss %.4f (difference %+.4f); "
              "closest pair %.3f m at %.2f s, %.3f m between steps; team energy in-process %.3f, processes %.3f\n",
              f.steps, pr["wall_time_s"].get<double>(), xi_in, f.final_xi_norm, f.final_xi_norm - xi_in, f.min_pair_m,
              f.min_pair_t_s, f.chord_min_pair_m, in["energy"]["final"]["total"].get<double>(),
              pr["energy"]["final"]["total"].get<double>());
  assert_true(xi_in < 0.85);  // the reference itself settled (1.0 at the start)
  if (!(std::fabs(f.final_xi_norm - xi_in) <= kXiFinalTolerance)) {
    fail_msg("final xi/xi0 %.4f is not within %.3f of the loss-free in-process run's %.4f", f.final_xi_norm,
             kXiFinalTolerance, xi_in);
  }
  const auto in_rows = dfcov::test::read_csv(in_dir + "/metrics.csv");
  const auto pr_rows = dfcov::test::read_csv(pr_dir + "/metrics.csv");
  assert_int_equal(in_rows.size(), pr_rows.size());
  double worst_gap = 0.0;
  double worst_gap_t_s = 0.0;
  for (std::size_t k = 0; k < pr_rows.size(); ++k) {
    const double t_s = dfcov::test::number(pr_rows[k], "t");
    assert_true(std::fabs(dfcov::test::number(in_rows[k], "t") - t_s) < 1e-9);
    const double gap = std::fabs(dfcov::test::number(pr_rows[k], "xi_norm") - dfcov::test::number(in_rows[k], "xi_norm"));
    if (!(gap <= worst_gap)) {
      worst_gap = gap;
      worst_gap_t_s = t_s;
    }
  }
  std::printf("widest xi/xi0 gap to the in-process run: %.4f at %.2f s\n", worst_gap, worst_gap_t_s);
  if (!(worst_gap <= kXiCurveTolerance)) {
    fail_msg("xi/xi0 strays %.4f from the in-process run's at %.2f s (tolerance %.3f)", worst_gap, worst_gap_t_s,
             kXiCurveTolerance);
  }
  const double in_closest_m = in["run"]["min_pair_distance"].get<double>();
  if (!(f.min_pair_m >= in_closest_m - kClosestPairSlack_m)) {
    fail_msg("closest pair %.4f m, in-process %.4f m: loss brought them %.3f m closer than allowed", f.min_pair_m,
             in_closest_m, in_closest_m - kClosestPairSlack_m - f.min_pair_m);
  }
  if (!(f.min_pair_m >= kSafetyRadius_m) || !(f.chord_min_pair_m >= kSafetyRadius_m)) {
    fail_msg("a pair came within r: %.4f m at %.2f s (%.4f m between steps)", f.min_pair_m, f.min_pair_t_s,
             f.chord_min_pair_m);
  }
  assert_int_equal(f.max_collisions, 0);
  assert_int_equal(f.controller_errors, 0);
  assert_int_equal(f.dead_agents, 0);

  assert_int_equal(pr["processes"]["agents"].size(), 3);
  for (const auto& [id, agent] : pr["processes"]["agents"].items()) {
    if (agent["dead"].get<bool>()) fail_msg("agent %s died under loss", id.c_str());
    assert_false(agent["killed"].get<bool>());
    assert_int_equal(agent["steps_done"].get<long>(), kSteps);
    assert_int_equal(agent["faults"].get<long>(), 0);
    assert_int_equal(agent["watchdog_trips"].get<long>(), 0);
    assert_true(agent["torque_mode"].get<bool>());
    const bool unicycle = id == "3";
    const std::size_t drives = unicycle ? 2 : 4;
    assert_int_equal(agent["drives"].size(), drives);
    for (const auto& drive : agent["drives"]) {
      const double torque_s = drive["torque_control_s"].get<double>();
      std::printf("agent %s node %ld: %.2f s in torque control, axis state %ld, error 0x%lx\n", id.c_str(),
                  drive["node"].get<long>(), torque_s, drive["axis_state"].get<long>(), drive["axis_error"].get<long>());
      assert_int_equal(drive["axis_error"].get<long>(), 0);
      assert_int_equal(drive["axis_state"].get<long>(), kAxisStateClosedLoop);
      assert_int_equal(drive["control_mode"].get<long>(), kControlModeTorque);
      assert_true(torque_s >= kDuration_s - kTorqueControlSlack_s);
    }

    // The agent's own account: every step ticked, no controller error, velocity always known
    // from the encoders, the whole team heard, its drives clean, and the loss real.
    const std::string line = end_line(pr_dir, id);
    if (line.empty()) fail_msg("agent %s: no end line in its log", id.c_str());
    const long ticks = end_value(line, "ticks");
    const long odometry_ticks = end_value(line, "odometry_ticks");
    const double odometry_share = static_cast<double>(odometry_ticks) / static_cast<double>(ticks);
    std::printf("agent %s: ticks %ld, mocap fixes %ld, odometry ticks %ld (share %.3f), peak wheel torque %.3f N·m\n",
                id.c_str(), ticks, end_value(line, "mocap_fixes"), odometry_ticks, odometry_share,
                agent["peak_wheel_torque_nm"].get<double>());
    assert_int_equal(ticks, kSteps);
    assert_int_equal(end_value(line, "last_step"), kSteps);
    assert_int_equal(end_value(line, "controller_errors"), 0);
    assert_int_equal(end_value(line, "velocity_unknown_ticks"), 0);
    assert_int_equal(end_value(line, "neighbours_known"), 2);
    assert_true(firmware_drives_clean(id, line, drives));
    // A fix lost is a tick on odometry; loss-free, every one of the 240 arrives (0 odometry
    // ticks in the loss-free runs). Measured 0.150–0.258 (36 to 62 of 240) over six runs at 20 %;
    // the bounds are about four standard deviations of a binomial share of 240 at 0.2.
    if (!(odometry_share > 0.10 && odometry_share < 0.30)) {
      fail_msg("agent %s: odometry share %.3f: the loss is not 20 %%", id.c_str(), odometry_share);
    }
  }

  // Every robot moved at least half a metre: a team standing still would keep every distance.
  const std::map<std::string, double> moved = dfcov::test::start_to_end_m(pr_dir);
  assert_int_equal(moved.size(), 3);
  for (const auto& [id, moved_m] : moved) {
    std::printf("agent %s moved %.3f m\n", id.c_str(), moved_m);
    assert_true(moved_m > 0.5);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(robots_with_mass_deploy_under_20_percent_loss)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
