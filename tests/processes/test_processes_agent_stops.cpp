// (c) A robot dies in process mode: the fault agent_stops SIGKILLs its dfagent at 2 s. Its
// set-points stop, so its emulated drives' watchdogs trip (WATCHDOG_TIMER_EXPIRED, 0.25 s later)
// and the plant holds it still; the other agents answer every step to the end.
#include <cmath>

#include "process_test_support.hpp"
#include "dfcov_test.hpp"  // last

namespace {

constexpr double kStopAt_s = 2.0;
constexpr double kWatchdog_s = 0.25;
constexpr double kCoast_s = 0.75;  // the motors coast from full speed to rest (lag 0.05 s, 40 rev/s² limit)
constexpr double kStill_m = 1e-3;  // then the plant holds the robot: measured 0.7 mm over a 0.3 s coast window, ~0 after

void killed_agent_stops_and_its_drives_trip(void** /*state*/) {
  const std::string dir = dfcov::test::fresh_out_dir("stops");
  assert_int_equal(dfcov::test::run_dfsim(dfcov::test::scenario_path("agent_stops.toml"), dir, "processes"), 0);
  const nlohmann::json s = dfcov::test::read_summary(dir);
  assert_true(s.is_object());
  const long steps = s["steps"].get<long>();
  const nlohmann::json& agents = s["processes"]["agents"];

  const nlohmann::json& dead = agents["2"];
  assert_true(dead["killed"].get<bool>());
  assert_true(dead["dead"].get<bool>());
  assert_true(std::fabs(dead["dead_at_s"].get<double>() - kStopAt_s) < 1e-6);
  assert_true(dead["watchdog_trips"].get<long>() >= 1);
  assert_int_equal(dead["drives"].size(), 4);  // agent 2 is a single integrator: a mecanum base
  for (const auto& drive : dead["drives"]) {
    const auto& errors = drive["errors"];
    assert_true(std::find(errors.begin(), errors.end(), "WATCHDOG_TIMER_EXPIRED") != errors.end());
    assert_int_equal(drive["axis_state"].get<long>(), 1);  // idle
  }
  assert_string_equal(s["final_modes"]["2"].get<std::string>().c_str(), "dead");

  for (const char* id : {"1", "5"}) {
    const nlohmann::json& alive = agents[id];
    assert_false(alive["dead"].get<bool>());
    assert_int_equal(alive["steps_done"].get<long>(), steps);
    assert_int_equal(alive["watchdog_trips"].get<long>(), 0);
    for (const auto& drive : alive["drives"]) assert_int_equal(drive["axis_error"].get<long>(), 0);
  }

  // The dead robot is held still once its wheels have stopped; the others keep moving.
  const auto rows = dfcov::test::read_csv(dir + "/agents.csv");
  double x_first = NAN, y_first = NAN, x_last = NAN, y_last = NAN;
  double moved_alive_m = 0.0;
  std::map<std::string, std::pair<double, double>> alive_after_stop;
  for (const auto& row : rows) {
    const double t = dfcov::test::number(row, "t");
    const std::string id = row.at("id");
    if (id == "2" && t >= kStopAt_s + kWatchdog_s + kCoast_s) {
      if (std::isnan(x_first)) {
        x_first = dfcov::test::number(row, "x");
        y_first = dfcov::test::number(row, "y");
      }
      x_last = dfcov::test::number(row, "x");
      y_last = dfcov::test::number(row, "y");
      assert_string_equal(row.at("mode").c_str(), "dead");
    }
    if (id != "2" && t >= kStopAt_s) {
      const std::pair<double, double> p{dfcov::test::number(row, "x"), dfcov::test::number(row, "y")};
      if (alive_after_stop.count(id) == 0) alive_after_stop[id] = p;
      moved_alive_m = std::max(moved_alive_m, std::hypot(p.first - alive_after_stop[id].first, p.second - alive_after_stop[id].second));
    }
  }
  assert_false(std::isnan(x_first));
  std::printf("dead robot after its watchdog: moved %.6f m; the others moved up to %.3f m\n",
              std::hypot(x_last - x_first, y_last - y_first), moved_alive_m);
  assert_true(std::hypot(x_last - x_first, y_last - y_first) < kStill_m);
  assert_true(moved_alive_m > 0.05);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(killed_agent_stops_and_its_drives_trip)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
