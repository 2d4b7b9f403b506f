// dflaunch's operator console without DDS: the command parser (operator_command.hpp), the line
// reader on a real pipe (console_reader.hpp: lines split across writes, CR, too long, end of
// input, never waiting), the e-stops held and their confirmations (operator_estops.hpp), and
// the confirmation rule dflaunch shares with dfestop (dfcov/agent/estop_confirmation.hpp).
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

#include "dfcov/agent/estop_confirmation.hpp"
#include "dfcov/agent/fault_bits.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers
#include "launcher/console_reader.hpp"
#include "launcher/operator_command.hpp"
#include "launcher/operator_estops.hpp"

namespace {

using dfcov::agent::EStopConfirmation;
using dfcov::agent::kFaultEStop;
using dfcov::launcher::ConsoleLine;
using dfcov::launcher::ConsoleReader;
using dfcov::launcher::OperatorCommand;
using dfcov::launcher::OperatorEStops;
using dfcov::launcher::OperatorNote;
using dfcov::launcher::parse_operator_command;
using dfcov::launcher::ParsedCommand;
using Kind = OperatorCommand::Kind;

constexpr std::uint32_t kStopped = kFaultEStop | dfcov::agent::kFaultBaseUnhealthy;
constexpr std::uint32_t kDriving = dfcov::agent::kFaultLoopOverrun;  // other bits do not count

void the_commands_parse(void** /*state*/) {
  ParsedCommand p = parse_operator_command("estop 2");
  assert_true(p.error.empty());
  assert_int_equal(static_cast<int>(p.command.kind), static_cast<int>(Kind::estop));
  assert_false(p.command.every_robot);
  assert_int_equal(p.command.robot_id, 2);
  p = parse_operator_command("  RELEASE   all \r");
  assert_true(p.error.empty());
  assert_int_equal(static_cast<int>(p.command.kind), static_cast<int>(Kind::release));
  assert_true(p.command.every_robot);
  assert_int_equal(static_cast<int>(parse_operator_command("estop 65534").command.robot_id), 65534);
  assert_int_equal(static_cast<int>(parse_operator_command("status").command.kind), static_cast<int>(Kind::status));
  assert_int_equal(static_cast<int>(parse_operator_command("help").command.kind), static_cast<int>(Kind::help));
  p = parse_operator_command(" \t ");
  assert_true(p.error.empty());
  assert_int_equal(static_cast<int>(p.command.kind), static_cast<int>(Kind::none));
  assert_string_equal(dfcov::launcher::command_text(parse_operator_command("estop 7").command).c_str(), "estop 7");
  assert_string_equal(dfcov::launcher::command_text(parse_operator_command("release all").command).c_str(),
                      "release all");
}

void malformed_lines_are_refused_with_a_reason(void** /*state*/) {
  // 65535 is the every-robot instance, not a robot; 0 is the launcher's own id.
  for (const char* line : {"estop", "estop 0", "estop 65535", "estop 70000", "estop two", "estop 2x", "estop -2",
                           "estop 02", "estop 2 3", "release", "status now", "launch", "e-stop all", "estop all 2"}) {
    const ParsedCommand p = parse_operator_command(line);
    if (p.error.empty()) fail_msg("'%s' was taken as a command", line);
    assert_int_equal(static_cast<int>(p.command.kind), static_cast<int>(Kind::none));
  }
  assert_string_equal(parse_operator_command("launch").error.c_str(), "'launch' is not a command");
  assert_string_equal(parse_operator_command("estop 0").error.c_str(), "'0' is not a robot id (1-65534) or 'all'");
}

struct Pipe {
  Pipe() {
    int fds[2];
    assert_int_equal(pipe2(fds, O_CLOEXEC), 0);
    read_fd = fds[0];
    write_fd = fds[1];
  }
  ~Pipe() {
    close(read_fd);
    if (write_fd >= 0) close(write_fd);
  }
  void write_text(const std::string& text) const {
    assert_int_equal(write(write_fd, text.data(), text.size()), static_cast<ssize_t>(text.size()));
  }
  void close_writer() {
    close(write_fd);
    write_fd = -1;
  }
  int read_fd = -1;
  int write_fd = -1;
};

void lines_are_read_without_waiting(void** /*state*/) {
  Pipe p;
  ConsoleReader reader(p.read_fd);
  std::vector<ConsoleLine> lines;
  // Nothing written: returns at once (a blocking read would hang the test here).
  const auto before = std::chrono::steady_clock::now();
  assert_true(reader.read_lines(lines, 0.0).empty());
  assert_true(std::chrono::steady_clock::now() - before < std::chrono::milliseconds(100));
  assert_true(lines.empty());
  // A line in two writes comes whole, once its newline is there; a CR stays for the parser.
  p.write_text("esto");
  assert_true(reader.read_lines(lines, 0.0).empty());
  assert_true(lines.empty());
  p.write_text("p 2\r\nstatus\nhel");
  (void)reader.read_lines(lines, 0.0);
  assert_int_equal(lines.size(), 2);
  assert_string_equal(lines[0].text.c_str(), "estop 2\r");
  assert_string_equal(lines[1].text.c_str(), "status");
  assert_false(lines[0].too_long);
  // Too long: dropped whole, up to its newline, and the next line is read as usual.
  lines.clear();
  p.write_text("p\n" + std::string(ConsoleReader::kMaxLineBytes + 50, 'x') + "\nrelease 2\n" +
               std::string(ConsoleReader::kMaxLineBytes, 'y') + "\n");
  (void)reader.read_lines(lines, 0.0);
  assert_int_equal(lines.size(), 4);
  assert_string_equal(lines[0].text.c_str(), "help");
  assert_true(lines[1].too_long);
  assert_true(lines[1].text.empty());
  assert_string_equal(lines[2].text.c_str(), "release 2");
  assert_false(lines[3].too_long);  // exactly the limit is accepted
  // End of input: a last line without newline still counts; then the reader stops for good.
  lines.clear();
  p.write_text("estop all");
  p.close_writer();
  std::string note;
  for (int i = 0; i < 3 && note.empty(); ++i) note = reader.read_lines(lines, 0.0);
  assert_string_equal(note.c_str(),
                      "standard input closed: no more operator commands (SIGUSR1 still e-stops every robot)");
  assert_true(reader.ended());
  assert_int_equal(lines.size(), 1);
  assert_string_equal(lines[0].text.c_str(), "estop all");
  assert_true(reader.read_lines(lines, 1.0).empty());  // said once
  assert_int_equal(lines.size(), 1);
}

void dev_null_ends_at_once(void** /*state*/) {
  const int fd = open("/dev/null", O_RDONLY | O_CLOEXEC);
  assert_true(fd >= 0);
  ConsoleReader reader(fd);
  std::vector<ConsoleLine> lines;
  assert_false(reader.read_lines(lines, 0.0).empty());
  assert_true(reader.ended());
  assert_true(lines.empty());
  close(fd);
  ConsoleReader closed(fd);  // a descriptor not open: ended too, not retried
  assert_false(closed.read_lines(lines, 0.0).empty());
  assert_true(closed.ended());
}

OperatorCommand command(const char* line) { return parse_operator_command(line).command; }

bool says(const std::vector<OperatorNote>& notes, const std::string& text, bool warning = false) {
  for (const OperatorNote& n : notes) {
    if (n.text == text && n.warning == warning) return true;
  }
  return false;
}

void print_notes(const std::vector<OperatorNote>& notes) {
  for (const OperatorNote& n : notes) std::printf("%s%s\n", n.warning ? "! " : "", n.text.c_str());
}

void the_messages_are_the_estop_topics(void** /*state*/) {
  dfcov_msg_EStop m = OperatorEStops::message_for(command("estop 2"), 123.5);
  assert_int_equal(m.target_id, 2);
  assert_true(m.engaged);
  assert_true(m.time_s == 123.5);
  m = OperatorEStops::message_for(command("release all"), 124.0);
  assert_int_equal(m.target_id, dfcov_msg_kEStopEveryRobot);
  assert_false(m.engaged);
}

void one_robot_confirms_and_others_do_not_count(void** /*state*/) {
  OperatorEStops estops;
  std::vector<OperatorNote> notes = estops.sent(command("estop 2"), {1, 2}, 10.0);
  print_notes(notes);
  assert_true(says(notes, "dflaunch: estop 2 sent; waiting up to 5.0 s for robot 2 to confirm"));
  assert_string_equal(estops.held().c_str(), "robot 2");
  estops.heard(1, kStopped);  // another robot's bit says nothing about robot 2
  estops.heard(2, kDriving);  // robot 2 has not taken it yet
  assert_true(estops.follow(10.1).empty());
  estops.heard(2, kStopped);
  notes = estops.follow(10.2);
  print_notes(notes);
  assert_true(says(notes, "dflaunch: estop 2 confirmed by robot 2 (e-stop bit set)"));
  assert_true(estops.follow(20.0).empty());  // said once, not timed out later

  notes = estops.sent(command("release 2"), {1, 2}, 30.0);
  estops.heard(2, kStopped);
  assert_true(estops.follow(30.1).empty());
  estops.heard(2, kDriving);
  notes = estops.follow(30.2);
  assert_true(says(notes, "dflaunch: release 2 confirmed by robot 2 (e-stop bit clear)"));
  assert_string_equal(estops.held().c_str(), "none");
}

void every_robot_waits_for_the_team_heard(void** /*state*/) {
  OperatorEStops estops;
  std::vector<OperatorNote> notes = estops.sent(command("estop all"), {1, 2, 3}, 0.0);
  print_notes(notes);
  assert_true(says(notes, "dflaunch: estop all sent; waiting up to 5.0 s for robots 1, 2, 3 to confirm"));
  estops.heard(1, kStopped);
  estops.heard(2, kStopped);
  assert_true(estops.follow(1.0).empty());  // robot 3, heard before, has not confirmed
  estops.heard(4, kDriving);                // one joining now counts too
  estops.heard(3, kStopped);
  assert_true(estops.follow(2.0).empty());
  notes = estops.follow(5.0);
  print_notes(notes);
  assert_true(says(
      notes, "dflaunch: estop all NOT confirmed within 5.0 s: not by robot 4 (confirmed by robots 1, 2, 3)", true));
  assert_string_equal(estops.held().c_str(), "every robot");
}

void an_unheard_robot_times_out(void** /*state*/) {
  OperatorEStops estops;
  (void)estops.sent(command("estop 9"), {1}, 0.0);
  assert_true(estops.follow(4.9).empty());
  const std::vector<OperatorNote> notes = estops.follow(5.0);
  print_notes(notes);
  assert_true(
      says(notes,
           "dflaunch: estop 9 NOT confirmed within 5.0 s: robot 9 not heard (it gets the EStop if it joins while "
           "dflaunch runs)",
           true));
  OperatorEStops nobody;
  (void)nobody.sent(command("estop all"), {}, 0.0);
  assert_true(says(nobody.follow(6.0), "dflaunch: estop all NOT confirmed within 5.0 s: no robot heard", true));
}

void a_release_that_cannot_show_is_not_waited_for(void** /*state*/) {
  OperatorEStops estops;
  (void)estops.sent(command("estop all"), {1, 2}, 0.0);
  (void)estops.sent(command("estop 2"), {1, 2}, 0.0);
  estops.heard(1, kStopped);
  estops.heard(2, kStopped);
  (void)estops.follow(0.5);
  assert_string_equal(estops.held().c_str(), "every robot, robot 2");
  // Robot 1's own stop is released while every robot's holds: its bit stays set.
  std::vector<OperatorNote> notes = estops.sent(command("release 1"), {1, 2}, 1.0);
  print_notes(notes);
  assert_true(says(notes,
                   "dflaunch: release 1 sent; robot 1 stays stopped while this launcher's e-stop of every robot "
                   "holds ('release all' lifts it)"));
  assert_true(estops.follow(10.0).empty());  // nothing waited for, nothing timed out
  // Every robot's is released while robot 2's own holds: only robot 1 must clear.
  notes = estops.sent(command("release all"), {1, 2}, 20.0);
  print_notes(notes);
  assert_true(says(notes, "dflaunch: release all: robot 2 stays stopped by its own e-stop ('release ID' lifts it)"));
  assert_true(says(notes, "dflaunch: release all sent; waiting up to 5.0 s for robot 1 to confirm"));
  estops.heard(2, kStopped);
  estops.heard(1, kDriving);
  notes = estops.follow(20.5);
  assert_true(says(notes, "dflaunch: release all confirmed by robot 1 (e-stop bit clear)"));
}

void a_later_command_makes_an_earlier_one_moot(void** /*state*/) {
  OperatorEStops estops;
  (void)estops.sent(command("estop 2"), {2, 3}, 0.0);
  (void)estops.sent(command("estop 3"), {2, 3}, 0.0);  // another robot: both waited for
  std::vector<OperatorNote> notes = estops.sent(command("release 2"), {2, 3}, 0.1);
  print_notes(notes);
  assert_true(says(notes, "dflaunch: estop 2: no longer waited for (release 2 came after it)"));
  estops.heard(2, kDriving);
  estops.heard(3, kStopped);
  notes = estops.follow(0.2);
  print_notes(notes);
  assert_int_equal(notes.size(), 2);
  assert_true(says(notes, "dflaunch: estop 3 confirmed by robot 3 (e-stop bit set)"));
  assert_true(says(notes, "dflaunch: release 2 confirmed by robot 2 (e-stop bit clear)"));
}

void the_shared_rule_as_dfestop_uses_it(void** /*state*/) {
  // dfestop --all has just joined: a robot heard in the first second is not yet the team.
  EStopConfirmation all = EStopConfirmation::for_every_robot(true, 1.0);
  assert_false(all.done(5.0));  // nobody heard: never confirmed
  all.heard(1, kStopped);
  assert_false(all.done(0.5));
  assert_true(all.done(1.0));
  all.heard(2, kDriving);
  assert_false(all.done(1.5));
  assert_int_equal(all.agreeing(false).size(), 1);
  assert_int_equal(all.agreeing(false)[0], 2);
  // --robot 3 --release: only robot 3's bit, and clear.
  EStopConfirmation one = EStopConfirmation::for_robot(3, false);
  one.heard(4, kDriving);
  assert_false(one.done(0.0));
  assert_true(one.robots().empty());
  one.heard(3, kStopped);
  assert_false(one.done(0.0));
  one.heard(3, kDriving);
  assert_true(one.done(0.0));
  // Expected robots must answer; an exempt one is left out even when heard.
  EStopConfirmation team = EStopConfirmation::for_every_robot(false, 0.0);
  team.expect(1);
  team.expect(2);
  team.exempt(2);
  team.heard(2, kStopped);
  assert_false(team.done(0.0));
  team.heard(1, kDriving);
  assert_true(team.done(0.0));
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(the_commands_parse),
      cmocka_unit_test(malformed_lines_are_refused_with_a_reason),
      cmocka_unit_test(lines_are_read_without_waiting),
      cmocka_unit_test(dev_null_ends_at_once),
      cmocka_unit_test(the_messages_are_the_estop_topics),
      cmocka_unit_test(one_robot_confirms_and_others_do_not_count),
      cmocka_unit_test(every_robot_waits_for_the_team_heard),
      cmocka_unit_test(an_unheard_robot_times_out),
      cmocka_unit_test(a_release_that_cannot_show_is_not_waited_for),
      cmocka_unit_test(a_later_command_makes_an_earlier_one_moot),
      cmocka_unit_test(the_shared_rule_as_dfestop_uses_it),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
