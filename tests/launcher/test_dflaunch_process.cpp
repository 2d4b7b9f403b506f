// dflaunch as a process on a private DDS domain, against a test-side DdsLink that reads Mission
// (as a robot does) and writes AgentStatus (as a robot running some mission id does). Checked:
// the Mission carries the scenario's task, gains and grid and an id within 2 s of the wall-clock
// seconds; a robot's higher id heard before the first publish is followed by one; an id the
// robots would refuse is not published; a restarted launcher goes higher; a retask comes as a
// higher id at about its scenario time; a raster goes as DensityTiles of the mission's id; a
// broken scenario file or command line is exit 2 with the file named, a DDS configuration that
// cannot be opened exit 3. Timing is asserted only within generous windows.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "dds_test_support.hpp"
#include "dfcov/common/time_base.hpp"
#include "dfcov/dds/dds_link.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::dds::DdsLink;
using dfcov::dds::LinkConfig;
using dfcov::dds::Topic;
using dfcov::dds::topic_mask;
using dfcov::test::ChildProcess;

constexpr std::uint16_t kRobotId = 7;
constexpr double kMissionWait_s = 15.0;

// The robots' time base, computed here independently of the launcher's runtime library.
double wall_now_s() {
  const auto since_unix = std::chrono::system_clock::now().time_since_epoch();
  return std::chrono::duration<double>(since_unix).count() - static_cast<double>(dfcov::kEpochUnixS);
}

std::string log_path(const char* name) {
  return "/tmp/dflaunch_test_" + std::to_string(getpid()) + "_" + name + ".log";
}

// A robot's side: reads Mission and DensityTile; with a status mission id, says every 100 ms
// that robot kRobotId runs it.
class FakeRobot {
 public:
  explicit FakeRobot(std::uint32_t domain) : link_(std::make_unique<DdsLink>()) {
    LinkConfig config;
    config.agent_id = kRobotId;
    config.domain_id = domain;
    config.publishes = topic_mask(Topic::agent_status);
    config.subscribes = topic_mask(Topic::mission, Topic::density_tile);
    config.wake_on = topic_mask(Topic::mission);
    assert_int_equal(static_cast<int>(link_->start(config)), static_cast<int>(dfcov::Status::ok));
  }
  ~FakeRobot() { link_->stop(); }

  void say_mission_id(std::uint32_t id) { status_id_ = id; }

  // Every DensityTile of `mission_id` received so far (taken from the inbox), by tile_row·16 + tile_col.
  std::map<std::int32_t, dfcov_msg_DensityTile>& tiles_of(std::uint32_t mission_id) {
    dfcov_msg_DensityTile tile{};
    while (link_->take(tile)) tiles_[tile.mission_id][tile.tile_row * 16 + tile.tile_col] = tile;
    return tiles_[mission_id];
  }

  // The next Mission whose id is not `other` (and its arrival on the wall clock), within the wait.
  bool next_mission(dfcov_msg_Mission& out, double& arrived_wall_s, std::uint32_t other = 0) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(kMissionWait_s);
    while (std::chrono::steady_clock::now() < give_up) {
      speak();
      const std::uint64_t seen = link_->arrivals();
      dfcov_msg_Mission m{};
      while (link_->take(m)) {
        if (m.mission_id == other) continue;
        out = m;
        arrived_wall_s = wall_now_s();
        return true;
      }
      (void)link_->wait_arrival(seen, 50'000'000);
    }
    return false;
  }

  // Keeps speaking for a while (the launcher's roster line).
  void speak_for(double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
      speak();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

 private:
  void speak() {
    if (status_id_ == 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_spoke_ < std::chrono::milliseconds(100)) return;
    last_spoke_ = now;
    dfcov_msg_AgentStatus status{};
    status.agent_id = kRobotId;
    status.time_s = wall_now_s();
    status.mission_id = status_id_;
    (void)link_->publish(status);
  }

  std::unique_ptr<DdsLink> link_;
  std::map<std::uint32_t, std::map<std::int32_t, dfcov_msg_DensityTile>> tiles_;
  std::uint32_t status_id_ = 0;
  std::chrono::steady_clock::time_point last_spoke_{};
};

ChildProcess launch(const std::string& scenario, std::uint32_t domain, const char* log, double listen_s = 1.5) {
  return ChildProcess({DFLAUNCH_PATH, "--scenario", scenario, "--domain-id", std::to_string(domain), "--listen-s",
                       std::to_string(listen_s)},
                      log_path(log));
}

int stop(ChildProcess& launcher) {
  launcher.signal(SIGTERM);
  return launcher.wait();
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

void the_mission_is_the_scenarios_and_a_restart_goes_higher(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  FakeRobot robot(domain);
  ChildProcess first = launch(DFCOV_PROCESS_SCENARIO_DIR "/deployment_small.toml", domain, "first");
  assert_true(first.started());
  dfcov_msg_Mission m{};
  double arrived_s = 0.0;
  assert_true(robot.next_mission(m, arrived_s));
  std::printf("first mission %u arrived at %.3f\n", m.mission_id, arrived_s);
  // deployment_small.toml: uniform level 1, gains 1/1, a 40 m square from (−10, −10) in 0.5 m cells.
  assert_int_equal(m.task_kind, 0);
  assert_true(m.uniform_level == 1.0);
  assert_true(m.gain_coverage == 1.0);
  assert_true(m.gain_collision == 1.0);
  assert_true(m.origin_x_m == -10.0);
  assert_true(m.origin_y_m == -10.0);
  assert_true(m.cell_m == 0.5);
  assert_int_equal(m.cols, 80);
  assert_int_equal(m.rows, 80);
  assert_int_equal(m.density_tile_count, 0);
  // The issue second: at most 2 s before its arrival here, and not after it.
  assert_true(static_cast<double>(m.mission_id) <= arrived_s + 0.01);
  assert_true(static_cast<double>(m.mission_id) >= arrived_s - 2.0);
  assert_int_equal(stop(first), 0);
  const std::string out = first.output();
  std::printf("%s", out.c_str());
  assert_true(contains(out, "mission " + std::to_string(m.mission_id) + " (uniform)"));

  ChildProcess second = launch(DFCOV_PROCESS_SCENARIO_DIR "/deployment_small.toml", domain, "second");
  assert_true(second.started());
  dfcov_msg_Mission again{};
  assert_true(robot.next_mission(again, arrived_s, m.mission_id));
  std::printf("second launcher's mission %u\n", again.mission_id);
  assert_true(again.mission_id > m.mission_id);
  assert_int_equal(stop(second), 0);
  std::remove(log_path("first").c_str());
  std::remove(log_path("second").c_str());
}

void a_robots_higher_id_is_followed(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  FakeRobot robot(domain);
  // A robot runs an id 30 s ahead (say an earlier launcher's clock was ahead): the next is one above.
  const auto ahead = static_cast<std::uint32_t>(std::floor(wall_now_s())) + 30U;
  robot.say_mission_id(ahead);
  robot.speak_for(0.3);  // matched before the launcher listens
  ChildProcess launcher = launch(DFCOV_PROCESS_SCENARIO_DIR "/deployment_small.toml", domain, "ahead");
  assert_true(launcher.started());
  dfcov_msg_Mission m{};
  double arrived_s = 0.0;
  assert_true(robot.next_mission(m, arrived_s));
  std::printf("robot says %u, mission %u\n", ahead, m.mission_id);
  assert_int_equal(m.mission_id, ahead + 1U);
  robot.say_mission_id(ahead + 1U);
  robot.speak_for(2.5);
  assert_int_equal(stop(launcher), 0);
  const std::string out = launcher.output();
  std::printf("%s", out.c_str());
  assert_true(contains(out, "1 robot heard: 7 runs " + std::to_string(ahead + 1U)));
  std::remove(log_path("ahead").c_str());
}

void an_id_the_robots_would_refuse_is_not_published(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  FakeRobot robot(domain);
  // 57 s ahead: the next id would be more than kMissionIdLeadS − 5 s ahead of the clock.
  robot.say_mission_id(static_cast<std::uint32_t>(std::floor(wall_now_s())) + 57U);
  robot.speak_for(0.3);
  ChildProcess launcher = launch(DFCOV_PROCESS_SCENARIO_DIR "/deployment_small.toml", domain, "refused");
  assert_true(launcher.started());
  int status = -1;
  assert_true(dfcov::test::wait_until([&] { return launcher.exited(status); }, [&] { robot.speak_for(0.05); }));
  const std::string out = launcher.output();
  std::printf("%s", out.c_str());
  assert_int_equal(status, 4);
  assert_true(contains(out, "robots would refuse it"));
  assert_false(contains(out, "published at"));

  // One far beyond what any robot accepts is not a robot's: warned about and not counted.
  const double now_s = wall_now_s();
  robot.say_mission_id(static_cast<std::uint32_t>(std::floor(now_s)) + 100000U);
  robot.speak_for(0.3);
  ChildProcess second = launch(DFCOV_PROCESS_SCENARIO_DIR "/deployment_small.toml", domain, "forged");
  assert_true(second.started());
  dfcov_msg_Mission m{};
  double arrived_s = 0.0;
  assert_true(robot.next_mission(m, arrived_s));
  assert_true(static_cast<double>(m.mission_id) <= arrived_s + 0.01);
  assert_true(static_cast<double>(m.mission_id) >= arrived_s - 2.0);
  assert_int_equal(stop(second), 0);
  const std::string forged = second.output();
  std::printf("%s", forged.c_str());
  assert_true(contains(forged, "robot 7 reports mission id"));
  assert_true(contains(forged, "not counted"));
  std::remove(log_path("refused").c_str());
  std::remove(log_path("forged").c_str());
}

void a_retask_comes_as_a_higher_id_at_its_time(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  FakeRobot robot(domain);
  // retask_small.toml: uniform, then effective coverage at 2 s.
  ChildProcess launcher = launch(DFCOV_PROCESS_SCENARIO_DIR "/retask_small.toml", domain, "retask", 0.5);
  assert_true(launcher.started());
  dfcov_msg_Mission first{};
  double first_s = 0.0;
  assert_true(robot.next_mission(first, first_s));
  assert_int_equal(first.task_kind, 0);
  dfcov_msg_Mission retask{};
  double retask_s = 0.0;
  assert_true(robot.next_mission(retask, retask_s, first.mission_id));
  std::printf("mission %u at %.3f, retask %u at %.3f (%.2f s later)\n", first.mission_id, first_s, retask.mission_id,
              retask_s, retask_s - first_s);
  assert_int_equal(retask.task_kind, 3);
  assert_true(retask.required_coverage == 1.0);
  assert_true(retask.gain_coverage == first.gain_coverage);
  assert_int_equal(retask.cols, first.cols);
  assert_true(retask.mission_id > first.mission_id);
  assert_true(retask_s - first_s > 1.0);
  assert_true(retask_s - first_s < 6.0);
  assert_int_equal(stop(launcher), 0);
  const std::string out = launcher.output();
  std::printf("%s", out.c_str());
  assert_true(contains(out, "mission " + std::to_string(retask.mission_id) + " (effective)"));
  std::remove(log_path("retask").c_str());
}

void a_raster_goes_as_density_tiles_of_the_missions_id(void** /*state*/) {
  // A 20 × 17 grid of 1 m cells: 2 × 2 tiles, the top-right one mostly beyond the map (zero).
  const std::string base = "/tmp/dflaunch_test_" + std::to_string(getpid()) + "_raster";
  {
    std::ofstream csv(base + ".csv");
    for (int row = 16; row >= 0; --row) {  // the top row first, as in a picture
      for (int col = 0; col < 20; ++col) csv << (col == 0 ? "" : ", ") << 1 + col + 100 * row;
      csv << "\n";
    }
    std::ofstream(base + ".toml")
        << "name = \"raster\"\n[world]\norigin_m = [0.0, 0.0]\nsize_m = [20.0, 17.0]\ncell_m = 1.0\n"
           "[time]\nduration_s = 10.0\nperiod_s = 0.05\n"
           "[task]\nkind = \"static\"\ndensity = \"raster\"\nraster = \"" +
               base +
               ".csv\"\n"
               "[collision]\nsafety_m = 0.5\ndetection_m = 1.0\n"
               "[defaults]\ngains = { coverage = 2.0, collision = 3.0 }\n"
               "[[agents]]\nid = 1\ndynamics = \"single_integrator\"\nstart = [2.0, 2.0, 0.0]\n"
               "adf = { kind = \"gaussian\", amplitude = 3.0, sigma_m = 1.0 }\n";
  }
  const std::uint32_t domain = dfcov::test::private_domain_id();
  FakeRobot robot(domain);
  ChildProcess launcher = launch(base + ".toml", domain, "raster", 0.2);
  assert_true(launcher.started());
  dfcov_msg_Mission m{};
  double arrived_s = 0.0;
  assert_true(robot.next_mission(m, arrived_s));
  assert_int_equal(m.task_kind, 1);
  assert_int_equal(m.density_source, 1);
  assert_true(m.gain_coverage == 2.0);
  assert_true(m.gain_collision == 3.0);
  assert_int_equal(m.cols, 20);
  assert_int_equal(m.rows, 17);
  assert_int_equal(m.density_tile_count, 4);
  // The tiles go first, so they are in when the Mission is.
  assert_true(dfcov::test::wait_until([&] { return robot.tiles_of(m.mission_id).size() == 4; }, [] {}));
  const auto& tiles = robot.tiles_of(m.mission_id);
  const dfcov_msg_DensityTile& low = tiles.at(0);               // cells (0..15, 0..15)
  assert_true(low.values[0] == 1.0f);                           // col 0, row 0 (bottom)
  assert_true(low.values[3 * 16 + 5] == 1.0f + 5.0f + 300.0f);  // col 5, row 3
  const dfcov_msg_DensityTile& high = tiles.at(16 + 1);         // cells (16..19, 16)
  assert_true(high.values[0] == 1.0f + 16.0f + 1600.0f);
  assert_true(high.values[3] == 1.0f + 19.0f + 1600.0f);
  assert_true(high.values[4] == 0.0f);  // beyond the map
  assert_true(high.values[16] == 0.0f);
  assert_int_equal(stop(launcher), 0);
  const std::string out = launcher.output();
  std::printf("%s", out.c_str());
  assert_true(contains(out, "(static_density)"));
  assert_true(contains(out, "4 density tiles"));
  for (const char* ext : {".csv", ".toml"}) std::remove((base + ext).c_str());
  std::remove(log_path("raster").c_str());
}

void bad_input_is_exit_2_and_no_dds_exit_3(void** /*state*/) {
  const std::string broken = "/tmp/dflaunch_test_" + std::to_string(getpid()) + "_broken.toml";
  std::ofstream(broken) << "name = \"broken\"\n[world\nsize_m = [10.0, 10.0]\n";
  ChildProcess bad({DFLAUNCH_PATH, "--scenario", broken, "--domain-id", "0"}, log_path("broken"));
  assert_true(bad.started());
  assert_int_equal(bad.wait(), 2);
  std::string out = bad.output();
  std::printf("%s", out.c_str());
  assert_true(contains(out, broken));
  std::remove(broken.c_str());

  const std::string missing = "/tmp/dflaunch_test_" + std::to_string(getpid()) + "_missing.toml";
  ChildProcess absent({DFLAUNCH_PATH, "--scenario", missing}, log_path("missing"));
  assert_int_equal(absent.wait(), 2);
  out = absent.output();
  std::printf("%s", out.c_str());
  assert_true(contains(out, missing));

  ChildProcess no_scenario({DFLAUNCH_PATH, "--domain-id", "3"}, log_path("usage"));
  assert_int_equal(no_scenario.wait(), 2);
  assert_true(contains(no_scenario.output(), "--scenario"));
  ChildProcess bad_domain({DFLAUNCH_PATH, "--scenario", broken, "--domain-id", "999"}, log_path("usage"));
  assert_int_equal(bad_domain.wait(), 2);
  // A PKI folder without the launcher's identity: named, before DDS is touched.
  ChildProcess no_pki(
      {DFLAUNCH_PATH, "--scenario", DFCOV_PROCESS_SCENARIO_DIR "/deployment_small.toml", "--secure", "/tmp"},
      log_path("usage"));
  assert_int_equal(no_pki.wait(), 2);
  out = no_pki.output();
  std::printf("%s", out.c_str());
  assert_true(contains(out, "--secure: missing /tmp/identity_ca.pem"));

  // A Cyclone configuration that cannot be opened (an interface nobody has): exit 3.
  const std::string bad_dds = "/tmp/dflaunch_test_" + std::to_string(getpid()) + "_dds.xml";
  std::ofstream(bad_dds) << "<CycloneDDS><Domain><General><Interfaces><NetworkInterface address=\"10.255.255.254\"/>"
                            "</Interfaces></General></Domain></CycloneDDS>\n";
  ChildProcess no_dds({DFLAUNCH_PATH, "--scenario", DFCOV_PROCESS_SCENARIO_DIR "/deployment_small.toml", "--config",
                       bad_dds, "--domain-id", std::to_string(dfcov::test::private_domain_id())},
                      log_path("usage"));
  assert_int_equal(no_dds.wait(), 3);
  out = no_dds.output();
  std::printf("%s", out.c_str());
  assert_true(contains(out, "cannot join DDS domain"));
  std::remove(bad_dds.c_str());
  for (const char* name : {"broken", "missing", "usage"}) std::remove(log_path(name).c_str());
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_teardown(bad_input_is_exit_2_and_no_dds_exit_3, dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(the_mission_is_the_scenarios_and_a_restart_goes_higher, dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(a_robots_higher_id_is_followed, dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(an_id_the_robots_would_refuse_is_not_published, dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(a_retask_comes_as_a_higher_id_at_its_time, dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(a_raster_goes_as_density_tiles_of_the_missions_id, dfcov::test::kill_all_children),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
