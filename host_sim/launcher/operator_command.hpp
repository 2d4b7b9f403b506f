#pragma once
// One line of the operator's console on dflaunch's standard input (docs/launcher.md, "E-stop"):
//   estop all | estop ID | release all | release ID | status | help
// Pure: a line in, a command or the reason it is none out, so the parsing is tested alone.
#include <cstdint>
#include <string>
#include <string_view>

namespace dfcov::launcher {

// Named in every refusal, so the operator sees what is accepted.
inline constexpr const char* kOperatorCommands = "estop all, estop ID, release all, release ID, status, help";

struct OperatorCommand {
  enum class Kind : std::uint8_t { none, estop, release, status, help };
  Kind kind = Kind::none;  // none: a blank line, nothing to do
  bool every_robot = false;
  std::uint16_t robot_id = 0;  // 1–65534 when !every_robot (65535 is the every-robot instance)
};

struct ParsedCommand {
  OperatorCommand command;
  std::string error;  // why the line is no command ("'estp' is not a command"); empty for a command or a blank line
};

// Words are separated by blanks; case and surrounding blanks (and a trailing CR) do not matter.
ParsedCommand parse_operator_command(std::string_view line);

// "estop 2", "release all": the command as the launcher's lines name it.
std::string command_text(const OperatorCommand& command);

}  // namespace dfcov::launcher
