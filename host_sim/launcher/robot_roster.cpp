#include "launcher/robot_roster.hpp"

#include <algorithm>

#include "launcher/mission_id_choice.hpp"

namespace dfcov::launcher {

std::string RobotRoster::heard(std::uint16_t agent_id, std::uint32_t mission_id, double now_s, double wall_now_s,
                               bool estopped) {
  const bool known = robots_.count(agent_id) > 0;
  Robot& r = robots_[agent_id];
  const bool changed = !known || r.mission_id != mission_id;
  r.mission_id = mission_id;
  r.last_heard_s = now_s;
  r.estopped = estopped;
  if (mission_id == 0) return {};
  if (!plausible_reported_id(mission_id, wall_now_s)) {
    if (!changed) return {};  // said once per robot and id
    return "robot " + std::to_string(agent_id) + " reports mission id " + std::to_string(mission_id) +
           ", more than the lead a robot accepts ahead of this clock: not counted (a forged status, or a clock far "
           "off)";
  }
  highest_ = highest_ ? std::max(*highest_, mission_id) : mission_id;
  return {};
}

std::string RobotRoster::report(double now_s) const {
  std::vector<std::string> parts;
  for (const auto& [id, r] : robots_) {
    if (now_s - r.last_heard_s > kSilentAfter_s) continue;
    parts.push_back(std::to_string(id) + " runs " +
                    (r.mission_id == 0 ? std::string("none") : std::to_string(r.mission_id)) +
                    (r.estopped ? " (e-stopped)" : ""));
  }
  if (parts.empty()) return "no robot heard";
  std::string line = std::to_string(parts.size()) + (parts.size() == 1 ? " robot heard: " : " robots heard: ");
  for (std::size_t i = 0; i < parts.size(); ++i) line += (i == 0 ? "" : ", ") + parts[i];
  return line;
}

std::vector<std::uint16_t> RobotRoster::live(double now_s) const {
  std::vector<std::uint16_t> ids;
  for (const auto& [id, r] : robots_) {
    if (now_s - r.last_heard_s <= kSilentAfter_s) ids.push_back(id);
  }
  return ids;
}

}  // namespace dfcov::launcher
