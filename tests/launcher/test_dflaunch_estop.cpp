// dflaunch's operator e-stops (docs/launcher.md, "E-stop"), as a process whose standard input
// the test writes, against two real dfagents on the wall time base and a test-side participant
// that reads what goes on the wire (EStop) and what the robots report (AgentStatus). Checked:
//  - `estop 2` puts an EStop for robot 2 on the wire; robot 2 sets its e-stop bit, robot 1 does
//    not; dflaunch says robot 2 confirmed; `status` shows it; `release 2` clears it;
//  - `estop 9` (no such robot) is said not confirmed after 5 s, naming robot 9;
//  - malformed and too long lines each get one error naming the commands, and send nothing;
//  - `estop all` / `release all` reach both robots and are confirmed by both;
//  - the input closed: dflaunch keeps running without spinning (its CPU time), SIGUSR1 still
//    stops every robot, and the robots stay stopped once dflaunch has exited (latched);
//  - stdin /dev/null from the start: the mission still goes out, no spin, SIGUSR1 works.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "console_child.hpp"
#include "dds_test_support.hpp"
#include "dfcov/agent/fault_bits.hpp"
#include "dfcov/dds/dds_link.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::dds::DdsLink;
using dfcov::dds::LinkConfig;
using dfcov::dds::Topic;
using dfcov::dds::topic_mask;
using dfcov::test::ChildProcess;
using dfcov::test::ConsoleChild;

// Robots start, discover each other and tick at 20 Hz; generous on a loaded 2-core machine.
constexpr double kRobotWait_s = 20.0;
constexpr double kConfirmWait_s = 10.0;
// A launcher that polls its console at 20 Hz uses a few ms of CPU a second; a spinning one, all.
constexpr double kMaxIdleCpuShare = 0.2;

std::string temp_path(const std::string& name) {
  return "/tmp/dflaunch_estop_" + std::to_string(getpid()) + "_" + name;
}

std::string robot_file(std::uint16_t id, double x_m, std::uint32_t domain) {
  const std::string path = temp_path("robot_" + std::to_string(id) + ".toml");
  std::ofstream(path) << "agent_id = " << id << "\n"
                      << "[loop]\nclock = \"monotonic\"\nperiod_s = 0.05\ntime_base = \"wall\"\nclock_check = \"off\"\n"
                      << "[dds]\ndomain_id = " << domain << "\n"
                      << "[can]\ninterface = \"\"\n"
                      << "[robot]\ndynamics = \"single_integrator\"\nmax_speed_mps = 1.0\nmax_turn_radps = 1.0\n"
                      << "collision_radius_m = 0.5\ncomms_radius_m = 1.0\n"
                      << "start_x_m = " << x_m << "\nstart_y_m = 0.0\nstart_theta_rad = 0.0\n"
                      << "[adf]\nkind = \"gaussian\"\namplitude = 3.0\nsigma_x_m = 3.0\nsigma_y_m = 3.0\n";
  return path;
}

bool estop_bit(std::uint32_t faults) { return (faults & dfcov::agent::kFaultEStop) != 0; }

// Reads EStop (what anyone sends) and AgentStatus (what each robot says); also Mission.
class Wire {
 public:
  explicit Wire(std::uint32_t domain) : link_(std::make_unique<DdsLink>()) {
    LinkConfig config;
    config.agent_id = 100;
    config.domain_id = domain;
    config.subscribes = topic_mask(Topic::estop, Topic::agent_status, Topic::mission);
    assert_int_equal(static_cast<int>(link_->start(config)), static_cast<int>(dfcov::Status::ok));
  }
  ~Wire() { link_->stop(); }

  void take() {
    dfcov_msg_EStop e{};
    while (link_->take(e)) estops_.push_back(e);
    dfcov_msg_AgentStatus s{};
    while (link_->take(s)) {
      latest_[s.agent_id] = s;
      if (estop_bit(s.faults)) ++stopped_statuses_[s.agent_id];
    }
    dfcov_msg_Mission m{};
    while (link_->take(m)) ++missions_;
  }
  // Takes until done() or the wait ends; returns done().
  template <typename Done>
  bool within(double wait_s, Done done) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
    for (;;) {
      take();
      if (done()) return true;
      if (std::chrono::steady_clock::now() > give_up) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  void listen_for(double seconds) {
    (void)within(seconds, [] { return false; });
  }

  bool heard(std::uint16_t robot) const { return latest_.count(robot) > 0; }
  // The robot's latest status has the e-stop bit as `set`.
  bool bit_is(std::uint16_t robot, bool set) const {
    const auto r = latest_.find(robot);
    return r != latest_.end() && estop_bit(r->second.faults) == set;
  }
  // An EStop for target_id with `engaged` has arrived since the last clear_estops().
  bool got_estop(std::uint16_t target_id, bool engaged) const {
    return std::any_of(estops_.begin(), estops_.end(),
                       [&](const dfcov_msg_EStop& e) { return e.target_id == target_id && e.engaged == engaged; });
  }
  std::size_t estops_seen() const { return estops_.size(); }
  void clear_estops() { estops_.clear(); }
  // Statuses with the e-stop bit since the last clear_stopped().
  int stopped_statuses(std::uint16_t robot) const {
    const auto r = stopped_statuses_.find(robot);
    return r == stopped_statuses_.end() ? 0 : r->second;
  }
  void clear_stopped() { stopped_statuses_.clear(); }
  int missions() const { return missions_; }

 private:
  std::unique_ptr<DdsLink> link_;
  std::vector<dfcov_msg_EStop> estops_;
  std::map<std::uint16_t, dfcov_msg_AgentStatus> latest_;
  std::map<std::uint16_t, int> stopped_statuses_;
  int missions_ = 0;
};

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
std::size_t count_of(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

std::vector<std::string> launcher_args(std::uint32_t domain) {
  return {DFLAUNCH_PATH, "--scenario",           std::string(DFCOV_PROCESS_SCENARIO_DIR) + "/deployment_small.toml",
          "--domain-id", std::to_string(domain), "--listen-s",
          "0.5"};
}

// Until the launcher's output has `part` (it writes line-buffered to the file).
bool wait_for_output(Wire& wire, const ConsoleChild& launcher, const std::string& part, double wait_s) {
  return wire.within(wait_s, [&] { return contains(launcher.output(), part); });
}

// The launcher's CPU share over `seconds` while it has nothing to do.
double idle_cpu_share(Wire& wire, const ConsoleChild& launcher, double seconds) {
  const double before_s = launcher.cpu_s();
  wire.listen_for(seconds);
  const double share = (launcher.cpu_s() - before_s) / seconds;
  std::printf("dflaunch used %.1f %% of a CPU over %.1f s\n", 100.0 * share, seconds);
  return share;
}

void the_console_stops_and_releases_real_robots(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  Wire wire(domain);
  ChildProcess robot1({DFAGENT_PATH, "--config", robot_file(1, 0.0, domain)}, temp_path("robot_1.log"));
  ChildProcess robot2({DFAGENT_PATH, "--config", robot_file(2, 3.0, domain)}, temp_path("robot_2.log"));
  ConsoleChild launcher(launcher_args(domain), temp_path("dflaunch.log"));
  assert_true(robot1.started() && robot2.started() && launcher.started());
  if (!wait_for_output(wire, launcher, "2 robots heard", kRobotWait_s)) {
    fail_msg("the launcher did not hear both robots:\n%s", launcher.output().c_str());
  }
  // The launcher hearing both says nothing of this reader's own discovery, which can be later (under TSan).
  assert_true(wire.within(kRobotWait_s, [&] { return wire.bit_is(1, false) && wire.bit_is(2, false); }));

  // One robot, and one that is not there.
  wire.clear_stopped();
  assert_true(launcher.say("estop 9"));
  assert_true(launcher.say("estop 2"));
  assert_true(wire.within(kConfirmWait_s, [&] { return wire.got_estop(2, true) && wire.got_estop(9, true); }));
  assert_true(wire.within(kConfirmWait_s, [&] { return wire.bit_is(2, true); }));
  if (!wait_for_output(wire, launcher, "dflaunch: estop 2 confirmed by robot 2 (e-stop bit set)", kConfirmWait_s)) {
    fail_msg("%s", launcher.output().c_str());
  }
  wire.listen_for(1.0);
  assert_int_equal(wire.stopped_statuses(1), 0);  // robot 1 drives on
  assert_true(wire.bit_is(1, false));
  assert_true(wire.bit_is(2, true));
  assert_true(launcher.say("status"));
  assert_true(wait_for_output(wire, launcher, "e-stops held by this launcher: robots 2, 9", kConfirmWait_s));
  assert_true(contains(launcher.output(), "2 runs "));
  assert_true(contains(launcher.output(), " (e-stopped); e-stops held"));  // robot 2, the last in the line
  assert_true(wait_for_output(wire, launcher, "dflaunch: estop 9 NOT confirmed within 5.0 s: robot 9 not heard",
                              kConfirmWait_s));

  assert_true(launcher.say("release 2"));
  assert_true(wire.within(kConfirmWait_s, [&] { return wire.got_estop(2, false); }));
  assert_true(wire.within(kConfirmWait_s, [&] { return wire.bit_is(2, false); }));
  assert_true(
      wait_for_output(wire, launcher, "dflaunch: release 2 confirmed by robot 2 (e-stop bit clear)", kConfirmWait_s));

  // Malformed and too long: one error each, nothing on the wire, and the console still obeys.
  const std::vector<std::string> bad = {"estop",    "estop 0",       "estop two",
                                        "launch 2", "release 65535", std::string(300, 'e')};
  wire.listen_for(0.3);
  wire.clear_estops();
  for (const std::string& line : bad) assert_true(launcher.say(line));
  assert_true(wire.within(kConfirmWait_s, [&] { return count_of(launcher.output(), "nothing sent") == bad.size(); }));
  assert_int_equal(count_of(launcher.output(),
                            "the commands are: estop all, estop ID, release all, release ID, status, "
                            "help"),
                   bad.size());
  wire.listen_for(1.0);
  assert_int_equal(wire.estops_seen(), 0);
  assert_true(launcher.running());

  assert_true(launcher.say("estop all"));
  assert_true(wire.within(kConfirmWait_s, [&] { return wire.got_estop(dfcov_msg_kEStopEveryRobot, true); }));
  assert_true(wire.within(kConfirmWait_s, [&] { return wire.bit_is(1, true) && wire.bit_is(2, true); }));
  assert_true(wait_for_output(wire, launcher, "dflaunch: estop all confirmed by robots 1, 2", kConfirmWait_s));
  assert_true(launcher.say("release all"));
  assert_true(wire.within(kConfirmWait_s, [&] { return wire.bit_is(1, false) && wire.bit_is(2, false); }));
  assert_true(wait_for_output(wire, launcher, "dflaunch: release all confirmed by robots 1, 2", kConfirmWait_s));

  // The input ends: the launcher stays, idle, and SIGUSR1 is still an e-stop of every robot.
  launcher.close_input();
  assert_true(wait_for_output(wire, launcher, "standard input closed", kConfirmWait_s));
  assert_true(idle_cpu_share(wire, launcher, 3.0) < kMaxIdleCpuShare);
  assert_true(launcher.running());
  assert_int_equal(count_of(launcher.output(), "standard input closed"), 1);  // ended for good, not polled on
  wire.clear_estops();
  launcher.signal(SIGUSR1);
  assert_true(wire.within(kConfirmWait_s, [&] { return wire.got_estop(dfcov_msg_kEStopEveryRobot, true); }));
  assert_true(wire.within(kConfirmWait_s, [&] { return wire.bit_is(1, true) && wire.bit_is(2, true); }));
  assert_true(wire.within(kConfirmWait_s, [&] {
    return count_of(launcher.output(), "dflaunch: estop all confirmed by robots 1, 2") == 2;
  }));
  assert_true(contains(launcher.output(), "dflaunch: SIGUSR1: estop all"));

  // Latched: the robots stay stopped after the launcher is gone.
  launcher.signal(SIGTERM);
  assert_int_equal(launcher.wait(), 0);
  wire.listen_for(0.5);
  wire.clear_stopped();
  wire.listen_for(1.5);
  assert_true(wire.bit_is(1, true) && wire.bit_is(2, true));
  // Every status of the 1.5 s says stopped: with nothing new, one per 0.25 s (status_news.hpp).
  assert_true(wire.stopped_statuses(1) >= 5 && wire.stopped_statuses(2) >= 5);
  const std::string out = launcher.output();
  std::printf("%s", out.c_str());
  robot1.signal(SIGTERM);
  robot2.signal(SIGTERM);
  assert_int_equal(robot1.wait(), 0);
  assert_int_equal(robot2.wait(), 0);
  for (const char* name : {"robot_1.toml", "robot_2.toml", "robot_1.log", "robot_2.log", "dflaunch.log"}) {
    std::remove(temp_path(name).c_str());
  }
}

void stdin_dev_null_keeps_the_launcher_up(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  Wire wire(domain);
  ConsoleChild launcher(launcher_args(domain), temp_path("null.log"), ConsoleChild::Input::dev_null);
  assert_true(launcher.started());
  assert_true(wire.within(kConfirmWait_s, [&] { return wire.missions() > 0; }));
  assert_true(contains(launcher.output(), "dflaunch: standard input closed"));
  assert_true(idle_cpu_share(wire, launcher, 3.0) < kMaxIdleCpuShare);
  assert_true(launcher.running());
  assert_int_equal(count_of(launcher.output(), "standard input closed"), 1);
  launcher.signal(SIGUSR1);
  assert_true(wire.within(kConfirmWait_s, [&] { return wire.got_estop(dfcov_msg_kEStopEveryRobot, true); }));
  launcher.signal(SIGTERM);
  assert_int_equal(launcher.wait(), 0);
  const std::string out = launcher.output();
  std::printf("%s", out.c_str());
  assert_true(contains(out, "dflaunch: SIGUSR1: estop all"));
  assert_true(contains(out, "dflaunch: estop all sent; waiting up to 5.0 s for any robot to confirm"));
  std::remove(temp_path("null.log").c_str());
}

}  // namespace

int main() {
  std::signal(SIGPIPE, SIG_IGN);  // a launcher that died must fail an assertion, not kill the test
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_teardown(stdin_dev_null_keeps_the_launcher_up, dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(the_console_stops_and_releases_real_robots, dfcov::test::kill_all_children),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
