#include "launcher/operator_estops.hpp"

#include <algorithm>
#include <cstdio>

namespace dfcov::launcher {

namespace {

using Kind = OperatorCommand::Kind;

// "robot 2", "robots 1, 2, 5".
std::string robots_text(const std::vector<std::uint16_t>& ids) {
  std::string text = ids.size() == 1 ? "robot " : "robots ";
  for (std::size_t i = 0; i < ids.size(); ++i) text += (i == 0 ? "" : ", ") + std::to_string(ids[i]);
  return text;
}

std::string seconds_text(double s) {
  char text[32];
  (void)std::snprintf(text, sizeof text, "%.1f s", s);
  return text;
}

bool same_target(const OperatorCommand& a, const OperatorCommand& b) {
  return a.every_robot == b.every_robot && (a.every_robot || a.robot_id == b.robot_id);
}
bool overlap(const OperatorCommand& a, const OperatorCommand& b) {
  return a.every_robot || b.every_robot || a.robot_id == b.robot_id;
}

}  // namespace

dfcov_msg_EStop OperatorEStops::message_for(const OperatorCommand& command, double wall_time_s) {
  dfcov_msg_EStop stop{};
  stop.target_id = command.every_robot ? dfcov_msg_kEStopEveryRobot : command.robot_id;
  stop.engaged = command.kind == Kind::estop;
  stop.time_s = wall_time_s;
  return stop;
}

std::vector<OperatorNote> OperatorEStops::sent(const OperatorCommand& command, const std::vector<std::uint16_t>& live,
                                               double now_s) {
  std::vector<OperatorNote> notes;
  const bool engage = command.kind == Kind::estop;
  const std::string what = command_text(command);
  if (command.every_robot) {
    every_held_ = engage;
  } else {
    const auto at = std::lower_bound(robots_held_.begin(), robots_held_.end(), command.robot_id);
    const bool held = at != robots_held_.end() && *at == command.robot_id;
    if (engage && !held) robots_held_.insert(at, command.robot_id);
    if (!engage && held) robots_held_.erase(at);
  }

  // A robot drives again only once its own stop and the every-robot stop are both released, so
  // a release that leaves one of ours engaged can not show in the robot's bit: not waited for.
  if (!engage && !command.every_robot && every_held_) {
    notes.push_back({"dflaunch: " + what + " sent; robot " + std::to_string(command.robot_id) +
                     " stays stopped while this launcher's e-stop of every robot holds ('release all' lifts it)"});
    return notes;
  }
  agent::EStopConfirmation confirmation = command.every_robot
                                              ? agent::EStopConfirmation::for_every_robot(engage, 0.0)
                                              : agent::EStopConfirmation::for_robot(command.robot_id, engage);
  if (command.every_robot) {
    for (const std::uint16_t id : live) confirmation.expect(id);
  }
  if (command.every_robot && !engage && !robots_held_.empty()) {
    for (const std::uint16_t id : robots_held_) confirmation.exempt(id);
    notes.push_back(
        {"dflaunch: " + what + ": " + robots_text(robots_held_) +
         (robots_held_.size() == 1 ? " stays stopped by its own e-stop" : " stay stopped by their own e-stops") +
         " ('release ID' lifts it)"});
    if (confirmation.robots().empty() && !live.empty()) {
      notes.push_back({"dflaunch: " + what + " sent; no robot heard can confirm it"});
      return notes;
    }
  }
  forget_overlapping(command, notes);
  const std::vector<std::uint16_t> waiting =
      command.every_robot ? confirmation.agreeing(false) : std::vector<std::uint16_t>{command.robot_id};
  notes.push_back({"dflaunch: " + what + " sent; waiting up to " + seconds_text(kConfirmWithin_s) + " for " +
                   (waiting.empty() ? std::string("any robot") : robots_text(waiting)) + " to confirm"});
  awaited_.push_back({command, confirmation, now_s});
  return notes;
}

void OperatorEStops::forget_overlapping(const OperatorCommand& command, std::vector<OperatorNote>& notes) {
  for (auto a = awaited_.begin(); a != awaited_.end();) {
    const bool moot =
        overlap(a->command, command) && (a->command.kind != command.kind || same_target(a->command, command));
    if (!moot) {
      ++a;
      continue;
    }
    notes.push_back({"dflaunch: " + command_text(a->command) + ": no longer waited for (" + command_text(command) +
                     " came after it)"});
    a = awaited_.erase(a);
  }
}

void OperatorEStops::heard(std::uint16_t agent_id, std::uint32_t faults) {
  for (Awaited& a : awaited_) a.confirmation.heard(agent_id, faults);
}

std::vector<OperatorNote> OperatorEStops::follow(double now_s) {
  std::vector<OperatorNote> notes;
  for (auto a = awaited_.begin(); a != awaited_.end();) {
    const double waited_s = now_s - a->sent_s;
    const std::string what = command_text(a->command);
    if (a->confirmation.done(waited_s)) {
      notes.push_back({"dflaunch: " + what + " confirmed by " + robots_text(a->confirmation.agreeing(true)) +
                       (a->command.kind == Kind::estop ? " (e-stop bit set)" : " (e-stop bit clear)")});
    } else if (waited_s >= kConfirmWithin_s) {
      const std::vector<std::uint16_t> yes = a->confirmation.agreeing(true);
      const std::vector<std::uint16_t> no = a->confirmation.agreeing(false);
      std::string why = !no.empty()              ? "not by " + robots_text(no)
                        : a->command.every_robot ? std::string("no robot heard")
                                                 : "robot " + std::to_string(a->command.robot_id) +
                                                       " not heard (it gets the EStop if it joins while dflaunch runs)";
      if (!yes.empty()) why += " (confirmed by " + robots_text(yes) + ")";
      notes.push_back(
          {"dflaunch: " + what + " NOT confirmed within " + seconds_text(kConfirmWithin_s) + ": " + why, true});
    } else {
      ++a;
      continue;
    }
    a = awaited_.erase(a);
  }
  return notes;
}

std::string OperatorEStops::held() const {
  std::string text = every_held_ ? "every robot" : "";
  if (!robots_held_.empty()) text += (text.empty() ? "" : ", ") + robots_text(robots_held_);
  return text.empty() ? "none" : text;
}

}  // namespace dfcov::launcher
