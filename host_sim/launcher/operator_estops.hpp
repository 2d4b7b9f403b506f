#pragma once
// The e-stops dflaunch's operator gives (operator_command.hpp, SIGUSR1): which of its EStop
// instances it holds engaged, and for each command sent whether the robots concerned confirm
// through their AgentStatus fault bit within kConfirmWithin_s (the rule dfestop uses:
// dfcov/agent/estop_confirmation.hpp). Plain C++: the caller publishes the EStop, hands in the
// statuses and the time (steady seconds) and prints the lines, so it is tested without DDS.
#include <cstdint>
#include <string>
#include <vector>

#include "dfcov.h"
#include "dfcov/agent/estop_confirmation.hpp"
#include "launcher/operator_command.hpp"

namespace dfcov::launcher {

struct OperatorNote {
  std::string text;
  bool warning = false;  // not confirmed: for stderr
};

class OperatorEStops {
 public:
  // As long as dfestop waits by default: robots tick at 10–20 Hz, so a robot that has not
  // confirmed by then is not hearing us (or is not there).
  static constexpr double kConfirmWithin_s = 5.0;

  // The EStop an estop or release command sends; wall_time_s: the stamp (for logs only).
  static dfcov_msg_EStop message_for(const OperatorCommand& command, double wall_time_s);

  // After the EStop of `command` is written: what is now held, what is waited for (the robots
  // in `live`, heard lately, and any heard from now on), and the lines saying so.
  std::vector<OperatorNote> sent(const OperatorCommand& command, const std::vector<std::uint16_t>& live, double now_s);

  // One AgentStatus.
  void heard(std::uint16_t agent_id, std::uint32_t faults);

  // Commands confirmed since the last call, and those whose time ran out.
  std::vector<OperatorNote> follow(double now_s);

  // "every robot, robot 2" (the instances this launcher holds engaged), or "none".
  std::string held() const;

 private:
  struct Awaited {
    OperatorCommand command;
    agent::EStopConfirmation confirmation;
    double sent_s;
  };
  // A later command for the same robots makes an earlier one moot (estop 2, then release 2).
  void forget_overlapping(const OperatorCommand& command, std::vector<OperatorNote>& notes);

  bool every_held_ = false;
  std::vector<std::uint16_t> robots_held_;  // ascending
  std::vector<Awaited> awaited_;
};

}  // namespace dfcov::launcher
