// dfmonitor's own logic without DDS: the robot table (capacity, bad samples), silence, speed
// from two poses, the names of modes, faults and drives, the fixed columns and the screen.
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "dfcov/agent/fault_bits.hpp"
#include "dfcov/monitor/fields.hpp"
#include "dfcov/monitor/frame_format.hpp"
#include "dfcov/monitor/names.hpp"
#include "dfcov/monitor/pose_speed.hpp"
#include "dfcov/monitor/robot_table.hpp"
#include "dfcov/monitor/screen.hpp"
#include "dfcov/monitor/silence.hpp"
#include "dfcov_test.hpp"  // last

namespace {

using namespace dfcov::monitor;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// id state mode x_m y_m theta_deg speed_mps xi age_s overruns worst_us rejected bad mission clock_ms
// faults drives
constexpr std::size_t kColumns = 17;

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  std::string token;
  while (in >> token) out.push_back(token);
  return out;
}

// Where the k-th token (0-based) of a line ends.
std::size_t end_of_token(const std::string& line, std::size_t k) {
  std::size_t at = 0;
  for (std::size_t i = 0; i <= k; ++i) {
    at = line.find_first_not_of(' ', at);
    at = line.find(' ', at);
  }
  return at;
}

PoseSample pose(std::uint16_t id, double t_s, double x_m, double y_m, double theta_rad = 0.0) {
  PoseSample p;
  p.agent_id = id;
  p.time_s = t_s;
  p.x_m = x_m;
  p.y_m = y_m;
  p.theta_rad = theta_rad;
  return p;
}

StatusSample status(std::uint16_t id, double xi) {
  StatusSample s;
  s.agent_id = id;
  s.time_s = 1.0;
  s.local_error = xi;
  return s;
}

FrameContext at(double now_s) {
  FrameContext c;
  c.domain_id = 7;
  c.now_s = now_s;
  c.silent_after_s = 1.0;
  return c;
}

void a_robot_is_silent_only_after_the_threshold(void** /*state*/) {
  RobotTable table;
  table.on_pose(pose(3, 0.0, 1.0, 2.0), 10.0);
  const RobotRow& row = table.rows().at(0);
  assert_false(is_silent(row, 10.9, 1.0));
  assert_false(is_silent(row, 11.0, 1.0));  // exactly the threshold: not yet
  assert_true(is_silent(row, 11.01, 1.0));
  assert_string_equal(tokens(robot_line(row, at(10.5)))[1].c_str(), "live");
  assert_string_equal(tokens(robot_line(row, at(12.0)))[1].c_str(), "SILENT");
  assert_true(header_line(table, at(12.0)).find("1 robots, 1 silent") != std::string::npos);
  // Heard again (a status is enough): live again, its age from the new sample.
  table.on_status(status(3, 5.0), 12.0);
  assert_string_equal(tokens(robot_line(table.rows().at(0), at(12.2)))[1].c_str(), "live");
  assert_close(age_s(table.rows().at(0), 12.25), 0.25, 1e-12, 0.0);
}

void speed_comes_from_two_poses_by_their_stamps(void** /*state*/) {
  assert_close(speed_mps(pose(1, 1.0, 0.0, 0.0), pose(1, 1.5, 3.0, 4.0)), 10.0, 1e-12, 0.0);
  assert_true(std::isnan(speed_mps(pose(1, 1.0, 0.0, 0.0), pose(1, 1.0, 3.0, 4.0))));  // same stamp
  assert_true(std::isnan(speed_mps(pose(1, 2.0, 0.0, 0.0), pose(1, 1.0, 3.0, 4.0))));  // clock went back

  RobotTable table;
  table.on_pose(pose(1, 1.0, 0.0, 0.0), 100.0);
  assert_true(std::isnan(table.rows().at(0).speed_mps));  // one pose: no speed yet
  assert_string_equal(tokens(robot_line(table.rows().at(0), at(100.0)))[6].c_str(), "-");
  // Arrival times are far apart; the stamps are 2 s apart: 5 m in 2 s.
  table.on_pose(pose(1, 3.0, 3.0, 4.0), 100.01);
  assert_close(table.rows().at(0).speed_mps, 2.5, 1e-12, 0.0);
  assert_string_equal(tokens(robot_line(table.rows().at(0), at(100.02)))[6].c_str(), "2.50");
  // An agent restarted with its clock at zero: its pose is taken, its speed unknown until the next.
  table.on_pose(pose(1, 0.0, 7.0, 7.0), 100.03);
  assert_close(table.rows().at(0).pose.x_m, 7.0, 0.0, 0.0);
  assert_true(std::isnan(table.rows().at(0).speed_mps));
}

void bad_samples_are_counted_and_never_shown(void** /*state*/) {
  RobotTable table;
  table.on_pose(pose(4, 1.0, 1.0, 2.0, 0.5), 0.0);
  table.on_status(status(4, 12.5), 0.0);
  const std::string good = robot_line(table.rows().at(0), at(0.1));
  assert_int_equal(tokens(good).size(), kColumns);

  table.on_pose(pose(4, 1.05, kNaN, 2.0), 0.5);
  table.on_pose(pose(4, 1.05, 1.0, kInf), 0.5);
  table.on_pose(pose(4, kNaN, 1.0, 2.0), 0.5);
  StatusSample bad_xi = status(4, kNaN);
  table.on_status(bad_xi, 0.5);
  StatusSample bad_count = status(4, 1.0);
  bad_count.drive_count = 200;  // beyond its array
  table.on_status(bad_count, 0.5);
  const RobotRow& row = table.rows().at(0);
  assert_int_equal(row.bad_samples, 5);
  assert_close(row.pose.x_m, 1.0, 0.0, 0.0);
  assert_close(row.status.local_error, 12.5, 0.0, 0.0);
  assert_close(row.last_heard_s, 0.5, 0.0, 0.0);  // a bad sample still says it is talking
  const std::vector<std::string> t = tokens(robot_line(row, at(0.6)));
  assert_int_equal(t.size(), kColumns);
  assert_string_equal(t[3].c_str(), "1.00");
  assert_string_equal(t[7].c_str(), "12.5");
  assert_string_equal(t[12].c_str(), "5");

  // A bad first sample makes a row with nothing known, which still has every column.
  table.on_pose(pose(9, kNaN, kNaN, kNaN), 1.0);
  const std::vector<std::string> unknown = tokens(robot_line(table.rows().at(1), at(1.0)));
  assert_int_equal(unknown.size(), kColumns);
  assert_string_equal(unknown[2].c_str(), "-");
  assert_string_equal(unknown[3].c_str(), "-");
  assert_string_equal(unknown[7].c_str(), "-");
}

void huge_values_keep_the_columns(void** /*state*/) {
  RobotTable table;
  table.on_pose(pose(2, 0.0, 1e300, -1e300, 1e10), 0.0);
  table.on_pose(pose(2, 1e-300, -1e300, 1e300, -1e10), 0.0);  // speed overflows to +inf
  StatusSample s = status(2, -1.7e308);
  s.loop_overruns = 0xffffffffu;
  s.worst_cycle_us = 0xfffffffeu;
  s.rejected_samples = 0xffffffffu;
  s.mission_id = 0xffffffffu;
  s.clock_error_us = 0xfffffffeu;  // the largest known bound: 4294967.294 ms
  s.faults = 0xffffffffu;
  s.mode = 250;
  table.on_status(s, 0.0);
  const std::string line = robot_line(table.rows().at(0), at(1e9));
  const std::vector<std::string> t = tokens(line);
  assert_int_equal(t.size(), kColumns);
  assert_string_equal(t[2].c_str(), "coverage");  // the pose's mode wins over the status's 250
  assert_true(t[3].find('e') != std::string::npos);
  assert_string_equal(t[9].c_str(), "4294967295");
  assert_string_equal(t[10].c_str(), "4294967294");
  assert_string_equal(t[13].c_str(), "4294967295");
  assert_true(t[14].find('e') != std::string::npos);  // too wide for its field: exponent form
  // The fixed columns end where an ordinary line's do: nothing shifted.
  RobotTable small;
  small.on_pose(pose(2, 0.0, 1.0, 1.0), 0.0);
  small.on_status(status(2, 1.0), 0.0);
  const std::string ordinary = robot_line(small.rows().at(0), at(0.0));
  assert_int_equal(end_of_token(line, 14), end_of_token(ordinary, 14));
}

void robots_beyond_capacity_are_counted_not_shown(void** /*state*/) {
  RobotTable table(2);
  table.on_pose(pose(5, 0.0, 0.0, 0.0), 0.0);
  table.on_pose(pose(3, 0.0, 0.0, 0.0), 0.0);
  table.on_pose(pose(7, 0.0, 0.0, 0.0), 0.0);
  table.on_status(status(65535, 1.0), 0.0);
  assert_int_equal(table.rows().size(), 2);
  assert_int_equal(table.rows()[0].agent_id, 3);  // id order
  assert_int_equal(table.rows()[1].agent_id, 5);
  assert_int_equal(table.overflow_samples(), 2);
  // The robots it holds are still updated.
  table.on_pose(pose(5, 1.0, 2.0, 0.0), 0.5);
  assert_close(table.rows()[1].pose.x_m, 2.0, 0.0, 0.0);
  const std::vector<std::string> lines = frame_lines(table, at(0.5));
  assert_int_equal(lines.size(), 4);  // header, columns, two robots
  assert_true(lines[0].find("table full (2 robots): 2 samples of other robots not shown") != std::string::npos);
  assert_int_equal(tokens(lines[1]).size(), kColumns);
  assert_string_equal(tokens(lines[2])[0].c_str(), "3");
}

void faults_and_drives_are_named(void** /*state*/) {
  using namespace dfcov::agent;
  assert_string_equal(fault_names(0).c_str(), "-");
  assert_string_equal(fault_names(kFaultNoMission | kFaultEStop).c_str(), "no_mission,estop");
  assert_string_equal(fault_names(kFaultVelocityUnknown | (1u << 31)).c_str(), "velocity_unknown,bit31");
  assert_string_equal(fault_names(kFaultIdConflict).c_str(), "id_conflict");
  // Every bit the agent defines has a name.
  for (const std::uint32_t bit : {kFaultBaseUnhealthy, kFaultNoMission, kFaultControllerError, kFaultMissionRejected,
                                  kFaultCanTransmit, kFaultDdsPublish, kFaultLoopOverrun, kFaultEStop,
                                  kFaultVelocityUnknown, kFaultIdConflict}) {
    assert_true(fault_names(bit).find("bit") == std::string::npos);
  }
  assert_string_equal(mode_name(0).c_str(), "coverage");
  assert_string_equal(mode_name(3).c_str(), "idle");
  assert_string_equal(mode_name(9).c_str(), "mode?9");

  StatusSample s = status(1, 0.0);
  assert_string_equal(drives_text(s).c_str(), "-");  // ideal actuation: no drives
  s.drive_count = 3;
  s.drives[0] = {1, 2, 0, 0};
  s.drives[1] = {2, 3, 2, 0x02000000u};
  s.drives[2] = {3, 3, 3, 0};
  assert_string_equal(drives_text(s).c_str(), "1:run,2:FAULT/drive_error/0x02000000,3:FAULT/drive_silent");
  s.drives[0] = {9, 77, 99, 0};
  assert_string_equal(drive_text(s.drives[0]).c_str(), "9:state?/reason?");
  RobotTable table;
  table.on_status(s, 0.0);
  const std::vector<std::string> t = tokens(robot_line(table.rows().at(0), at(0.0)));
  assert_int_equal(t.size(), kColumns);
  assert_string_equal(t[16].c_str(), "9:state?/reason?,2:FAULT/drive_error/0x02000000,3:FAULT/drive_silent");
}

// AgentStatus.mission_id and clock_error_us (docs/time-base.md): the clock in ms, "unsync" when
// the robot's kernel does not call its clock synchronised.
void the_mission_and_the_clock_are_shown(void** /*state*/) {
  RobotTable table;
  StatusSample s = status(3, 1.0);
  s.mission_id = 31234567u;
  s.clock_error_us = 412;
  table.on_status(s, 0.0);
  std::vector<std::string> t = tokens(robot_line(table.rows().at(0), at(0.0)));
  assert_int_equal(t.size(), kColumns);
  assert_string_equal(t[13].c_str(), "31234567");
  assert_string_equal(t[14].c_str(), "0.412");
  s.clock_error_us = kClockErrorUnknown;
  s.time_s = 2.0;
  table.on_status(s, 0.1);
  t = tokens(robot_line(table.rows().at(0), at(0.1)));
  assert_string_equal(t[14].c_str(), "unsync");
  // Heard only by its pose: neither is known.
  RobotTable poses;
  poses.on_pose(pose(4, 1.0, 1.0, 2.0), 0.0);
  t = tokens(robot_line(poses.rows().at(0), at(0.0)));
  assert_string_equal(t[13].c_str(), "-");
  assert_string_equal(t[14].c_str(), "-");
  const std::vector<std::string> names = tokens(column_line());
  assert_string_equal(names[13].c_str(), "mission");
  assert_string_equal(names[14].c_str(), "clock_ms");
}

void fields_stay_in_their_width(void** /*state*/) {
  assert_string_equal(number_field(1.5, 6, 2).c_str(), "   1.50");
  assert_string_equal(number_field(kNaN, 4, 2).c_str(), "    -");
  assert_int_equal(number_field(-1.234e200, 9, 2).size(), 10);
  assert_int_equal(number_field(kInf, 9, 2).size(), 10);
  assert_string_equal(general_field(12.5, 6, 5).c_str(), "   12.5");
  assert_string_equal(count_field(42, 4).c_str(), "   42");
  assert_string_equal(text_field("ab", 4).c_str(), " ab  ");
}

void plain_output_has_no_escapes_and_a_terminal_is_redrawn(void** /*state*/) {
  const std::vector<std::string> lines = {"header", "0123456789"};
  const std::string plain = render(lines, ScreenMode{false, 0, 0}, true);
  assert_string_equal(plain.c_str(), "header\n0123456789\n\n");
  const std::string first = render(lines, ScreenMode{true, 4, 0}, true);
  assert_string_equal(first.c_str(), "\x1b[2J\x1b[?25l\x1b[Hhead\x1b[K\n0123\x1b[K\n\x1b[J");
  const std::string next = render(lines, ScreenMode{true, 0, 0}, false);
  assert_string_equal(next.c_str(), "\x1b[Hheader\x1b[K\n0123456789\x1b[K\n\x1b[J");
  // A terminal too short for every line: the last row it draws says how many it left out.
  const std::vector<std::string> many = {"a", "b", "c", "d", "e"};
  assert_string_equal(render(many, ScreenMode{true, 0, 4}, false).c_str(),
                      "\x1b[Ha\x1b[K\nb\x1b[K\n... 3 more lines (a taller terminal, or --plain)\x1b[K\n\x1b[J");
  assert_int_equal(render(many, ScreenMode{true, 0, 6}, false).find("more lines"), std::string::npos);
  assert_string_equal(render_end(ScreenMode{true, 0, 0}).c_str(), "\x1b[?25h");
  assert_string_equal(render_end(ScreenMode{false, 0, 0}).c_str(), "");
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(a_robot_is_silent_only_after_the_threshold),
      cmocka_unit_test(speed_comes_from_two_poses_by_their_stamps),
      cmocka_unit_test(bad_samples_are_counted_and_never_shown),
      cmocka_unit_test(huge_values_keep_the_columns),
      cmocka_unit_test(the_mission_and_the_clock_are_shown),
      cmocka_unit_test(robots_beyond_capacity_are_counted_not_shown),
      cmocka_unit_test(faults_and_drives_are_named),
      cmocka_unit_test(fields_stay_in_their_width),
      cmocka_unit_test(plain_output_has_no_escapes_and_a_terminal_is_redrawn),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
