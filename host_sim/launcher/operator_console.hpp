#pragma once
// dflaunch's operator console: commands on a file descriptor (its standard input), one per
// line, and SIGUSR1 (e-stop every robot). Serves them between the launcher's other work, never
// waiting for input (console_reader.hpp); sends the EStops on the launcher's link and prints
// what the robots confirm (operator_estops.hpp). Lines to stdout; refusals and unconfirmed
// stops to stderr.
#include <cstdint>

#include "launcher/console_reader.hpp"
#include "launcher/launcher_link.hpp"
#include "launcher/operator_estops.hpp"
#include "launcher/robot_roster.hpp"

namespace dfcov::launcher {

class OperatorConsole {
 public:
  OperatorConsole(int fd, LauncherLink& link) : reader_(fd), link_(link) {}

  // Every AgentStatus the launcher takes, for the confirmations.
  void heard(std::uint16_t agent_id, std::uint32_t faults) { estops_.heard(agent_id, faults); }

  // Reads and obeys what the operator typed, and says what was confirmed. estop_all_signalled:
  // SIGUSR1 came since the last call. now_s: steady seconds; wall_now_s: the EStop's stamp.
  void serve(const RobotRoster& roster, bool estop_all_signalled, double now_s, double wall_now_s);

 private:
  void obey(const OperatorCommand& command, const RobotRoster& roster, double now_s, double wall_now_s);

  ConsoleReader reader_;
  LauncherLink& link_;
  OperatorEStops estops_;
};

}  // namespace dfcov::launcher
