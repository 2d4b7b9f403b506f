#include "launcher/operator_console.hpp"

#include <cstdio>
#include <string>
#include <vector>

namespace dfcov::launcher {

namespace {

void print(const OperatorNote& note) { std::fprintf(note.warning ? stderr : stdout, "%s\n", note.text.c_str()); }

}  // namespace

void OperatorConsole::serve(const RobotRoster& roster, bool estop_all_signalled, double now_s, double wall_now_s) {
  if (estop_all_signalled) {
    std::printf("dflaunch: SIGUSR1: estop all\n");
    OperatorCommand every;
    every.kind = OperatorCommand::Kind::estop;
    every.every_robot = true;
    obey(every, roster, now_s, wall_now_s);
  }
  std::vector<ConsoleLine> lines;
  if (const std::string note = reader_.read_lines(lines, now_s); !note.empty()) {
    std::fprintf(stderr, "dflaunch: %s\n", note.c_str());
  }
  for (const ConsoleLine& line : lines) {
    if (line.too_long) {
      std::fprintf(stderr, "dflaunch: a line longer than %zu bytes ignored, nothing sent; the commands are: %s\n",
                   ConsoleReader::kMaxLineBytes, kOperatorCommands);
      continue;
    }
    const ParsedCommand parsed = parse_operator_command(line.text);
    if (!parsed.error.empty()) {
      std::fprintf(stderr, "dflaunch: %s, nothing sent; the commands are: %s\n", parsed.error.c_str(),
                   kOperatorCommands);
      continue;
    }
    obey(parsed.command, roster, now_s, wall_now_s);
  }
  for (const OperatorNote& note : estops_.follow(now_s)) print(note);
}

void OperatorConsole::obey(const OperatorCommand& command, const RobotRoster& roster, double now_s, double wall_now_s) {
  switch (command.kind) {
    case OperatorCommand::Kind::none:
      return;
    case OperatorCommand::Kind::help:
      std::printf(
          "dflaunch: commands, one per line: estop all | estop ID (stop every robot, or robot ID; latched until "
          "released) | release all | release ID | status (the robots heard, and the e-stops held); SIGUSR1 = "
          "estop all\n");
      return;
    case OperatorCommand::Kind::status:
      std::printf("dflaunch: status: %s; e-stops held by this launcher: %s\n", roster.report(now_s).c_str(),
                  estops_.held().c_str());
      return;
    case OperatorCommand::Kind::estop:
    case OperatorCommand::Kind::release:
      break;
  }
  if (const std::string e = link_.publish(OperatorEStops::message_for(command, wall_now_s)); !e.empty()) {
    std::fprintf(stderr, "dflaunch: %s failed: %s (try again, or use dfestop)\n", command_text(command).c_str(),
                 e.c_str());
    return;
  }
  for (const OperatorNote& note : estops_.sent(command, roster.live(now_s), now_s)) print(note);
}

}  // namespace dfcov::launcher
