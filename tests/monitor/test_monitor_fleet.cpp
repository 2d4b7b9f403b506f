// dfmonitor against a real fleet: a process-mode run with ideal actuation (three dfagents over
// DDS, no CAN) and dfmonitor in a pseudo-terminal on the run's domain, as an operator runs it.
//  (a) while the run goes: one line per robot of the scenario (1, 2, 5), each live, heard within
//      the last half second, in a plausible mode, inside the world, with a ξ_i, no drives (ideal
//      actuation) and no bad samples;
//  (b) one dfagent killed: that robot is marked SILENT while the others stay live;
//  (c) the run ended: every robot is marked SILENT, and dfmonitor ends with exit 0 on SIGTERM.
// Plus dfmonitor --plain on an empty domain through a pipe: blocks of text, no escape sequence.
#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <memory>
#include <set>
#include <string>

#include "fleet_run.hpp"
#include "monitor_frames.hpp"
#include "pty_child.hpp"
#include "test_children.hpp"
#include "dfcov_test.hpp"  // last

namespace {

using dfcov::test::MonitorFrame;
using dfcov::test::MonitorRow;

// monitor_fleet.toml: the robots and the world [-10, 30]².
const std::set<int> kRobots = {1, 2, 5};
constexpr double kWorldMin_m = -10.0;
constexpr double kWorldMax_m = 30.0;
constexpr double kMaxSpeed_mps = 2.0;
constexpr int kKilledRobot = 2;
constexpr double kRefresh_s = 0.2;
constexpr double kSilentAfter_s = 1.0;
// Generous: the agents join in about a second, but a shared 2-core machine can be slow.
constexpr double kPhaseLimit_s = 45.0;

// Not the DDS tests' 100 + pid % 100, and not dfsim's own default (1 + pid % 99).
std::uint32_t monitor_domain_id() { return 200u + static_cast<std::uint32_t>(getpid()) % 15u; }

std::string fresh_out_dir() {
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = std::string(tmp != nullptr ? tmp : "/tmp") + "/dfcov-monitor-" + std::to_string(getpid()) +
                          "-" + std::to_string(std::time(nullptr));
  const std::string command = "rm -rf '" + dir + "' && mkdir -p '" + dir + "'";
  return std::system(command.c_str()) == 0 ? dir : std::string();
}

bool only_the_robots(const MonitorFrame& frame) {
  std::set<int> ids;
  for (const auto& [id, row] : frame.robots) ids.insert(id);
  return ids == kRobots;
}

// A line of a robot that is running: live, heard recently, plausible values.
bool running_line(const MonitorRow& row) {
  const std::set<std::string> modes = {"coverage", "stopped", "waypoint", "idle"};
  const double x = row.number(dfcov::test::kColX);
  const double y = row.number(dfcov::test::kColY);
  const double speed = row.number(dfcov::test::kColSpeed);
  const double age = row.number(dfcov::test::kColAge);
  const bool speed_ok = row.columns[dfcov::test::kColSpeed] == "-" || (speed >= 0.0 && speed <= 1.5 * kMaxSpeed_mps);
  return row.state == "live" && modes.count(row.mode) == 1 && x >= kWorldMin_m && x <= kWorldMax_m &&
         y >= kWorldMin_m && y <= kWorldMax_m && std::isfinite(row.number(dfcov::test::kColXi)) && speed_ok &&
         age >= 0.0 && age < 0.5 && row.columns[dfcov::test::kColDrives] == "-" &&
         row.columns[dfcov::test::kColBad] == "0";
}

// Reads the monitor until a frame satisfies `done`; that frame, or an empty one at the limit.
// `from`: where in the output the frames not looked at yet begin.
MonitorFrame read_until(dfcov::test::PtyChild& monitor, std::size_t& from,
                        const std::function<bool(const MonitorFrame&)>& done) {
  for (double waited_s = 0.0; waited_s < kPhaseLimit_s; waited_s += kRefresh_s) {
    const bool open = monitor.read_for(kRefresh_s);
    for (const MonitorFrame& frame : dfcov::test::terminal_frames(monitor.output(), from)) {
      if (done(frame)) return frame;
    }
    if (!open) break;
  }
  return MonitorFrame{};
}

void print_frame(const char* what, const MonitorFrame& frame) {
  std::printf("%s: %s\n", what, frame.header.c_str());
  for (const auto& [id, row] : frame.robots) {
    std::string line;
    for (const std::string& c : row.columns) line += " " + c;
    std::printf("  %s\n", line.c_str());
  }
}

void monitor_shows_the_fleet_and_marks_the_silent(void** /*state*/) {
  const std::string dir = fresh_out_dir();
  assert_false(dir.empty());
  const std::uint32_t domain = monitor_domain_id();
  std::printf("domain %u, run in %s\n", domain, dir.c_str());
  // The monitor first, so it hears every robot from its first sample on.
  dfcov::test::PtyChild monitor({DFCOV_DFMONITOR_PATH, "--domain-id", std::to_string(domain), "--refresh-s",
                                 std::to_string(kRefresh_s), "--silent-after-s", std::to_string(kSilentAfter_s),
                                 "--duration-s", "170"},
                                250, 40);
  assert_true(monitor.started());
  auto run = std::make_unique<dfcov::test::FleetRun>(DFCOV_MONITOR_SCENARIO, dir, domain);
  assert_true(run->started());

  std::size_t looked_at = 0;
  // (a) every robot running
  const MonitorFrame running = read_until(monitor, looked_at, [](const MonitorFrame& f) {
    if (!only_the_robots(f)) return false;
    for (const auto& [id, row] : f.robots) {
      if (!running_line(row)) return false;
    }
    return f.header.find("3 robots, 0 silent") != std::string::npos;
  });
  print_frame("running", running);
  if (running.robots.empty()) {
    std::printf("monitor output (tail):\n%s\n",
                dfcov::test::strip_terminal_codes(monitor.output().substr(
                    monitor.output().size() > 4000 ? monitor.output().size() - 4000 : 0)).c_str());
  }
  assert_true(only_the_robots(running));

  // (b) one agent killed: silent, the others live
  const pid_t victim = run->agent_pid(kKilledRobot);
  assert_true(victim > 0);
  assert_int_equal(kill(victim, SIGKILL), 0);
  const MonitorFrame one_silent = read_until(monitor, looked_at, [](const MonitorFrame& f) {
    if (!only_the_robots(f)) return false;
    for (const auto& [id, row] : f.robots) {
      if (id == kKilledRobot ? row.state != "SILENT" : !running_line(row)) return false;
    }
    return f.robots.at(kKilledRobot).number(dfcov::test::kColAge) > kSilentAfter_s;
  });
  print_frame("one killed", one_silent);
  assert_true(only_the_robots(one_silent));

  // (c) the run ended: every robot silent. The monitor is read meanwhile: a terminal nobody
  // reads fills up and blocks its writer.
  run->interrupt();
  const MonitorFrame all_silent = read_until(monitor, looked_at, [](const MonitorFrame& f) {
    if (!only_the_robots(f)) return false;
    for (const auto& [id, row] : f.robots) {
      if (row.state != "SILENT") return false;
    }
    return f.header.find("3 robots, 3 silent") != std::string::npos;
  });
  print_frame("run ended", all_silent);
  assert_true(only_the_robots(all_silent));

  monitor.signal(SIGTERM);
  assert_int_equal(monitor.wait(), 0);
  // The cursor is shown again at the end.
  assert_true(monitor.output().rfind("\x1b[?25h") != std::string::npos);
  std::printf("dfsim ended with %d\n", run->wait(60.0));
}

void plain_output_is_text_only(void** /*state*/) {
  int out[2];
  assert_int_equal(pipe(out), 0);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    const std::string domain = std::to_string(monitor_domain_id() + 15u);  // nobody there
    execl(DFCOV_DFMONITOR_PATH, DFCOV_DFMONITOR_PATH, "--domain-id", domain.c_str(), "--refresh-s", "0.2",
          "--duration-s", "1", "--plain", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out[1]);
  std::string text;
  char buffer[4096];
  for (ssize_t n; (n = read(out[0], buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
  close(out[0]);
  int status = 0;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_true(WIFEXITED(status));
  assert_int_equal(WEXITSTATUS(status), 0);
  std::printf("%s", text.c_str());
  assert_true(text.find('\x1b') == std::string::npos);
  // A block per refresh over 1 s, and the last one at the end.
  std::size_t blocks = 0;
  for (std::size_t at = text.find("dfmonitor domain"); at != std::string::npos; at = text.find("dfmonitor domain", at + 1)) {
    ++blocks;
  }
  assert_true(blocks >= 3);
  assert_true(text.find("0 robots, 0 silent") != std::string::npos);
  assert_true(text.find("\n\n") != std::string::npos);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_teardown(monitor_shows_the_fleet_and_marks_the_silent, dfcov::test::kill_test_children),
      cmocka_unit_test_teardown(plain_output_is_text_only, dfcov::test::kill_test_children),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
