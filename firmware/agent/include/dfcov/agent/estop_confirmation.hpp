#pragma once
// Whether the robots an EStop is for show it in their AgentStatus fault bit (kFaultEStop): set
// after an engage, clear after a release. Shared by the operator's tools, dfestop and dflaunch
// (docs/agent.md, "E-stop"; docs/launcher.md), so both call a stop confirmed on the same rule.
// Plain C++: the caller hands in the statuses and the time since the EStop went out.
#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "dfcov/agent/fault_bits.hpp"

namespace dfcov::agent {

class EStopConfirmation {
 public:
  // engaged: what was sent.
  static EStopConfirmation for_robot(std::uint16_t agent_id, bool engaged) {
    return EStopConfirmation(agent_id, false, engaged, 0.0);
  }
  // listen_for_team_s: how long robots may still turn up before the ones heard are taken to be
  // the team (a tool that has just joined knows no one yet; one that has been listening, like
  // dflaunch, names them with expect() and needs no wait).
  static EStopConfirmation for_every_robot(bool engaged, double listen_for_team_s) {
    return EStopConfirmation(0, true, engaged, listen_for_team_s);
  }

  // A robot that must confirm even if it has not spoken since the EStop went out.
  void expect(std::uint16_t agent_id) {
    if (concerns(agent_id)) robots_.emplace(agent_id, false);
  }
  // A robot whose bit is held by something else (a release of every robot while its own stop
  // holds): it can not confirm, so it is not waited for.
  void exempt(std::uint16_t agent_id) {
    exempt_.insert(agent_id);
    robots_.erase(agent_id);
  }

  // One AgentStatus. The latest one of each robot counts.
  void heard(std::uint16_t agent_id, std::uint32_t faults) {
    if (!concerns(agent_id) || exempt_.count(agent_id) > 0) return;
    robots_[agent_id] = ((faults & kFaultEStop) != 0) == engaged_;
  }

  // Every robot concerned has confirmed (at least one, and for every robot the team is known).
  bool done(double elapsed_s) const {
    if (robots_.empty()) return false;
    for (const auto& [id, ok] : robots_) {
      if (!ok) return false;
    }
    return !every_ || elapsed_s >= listen_for_team_s_;
  }

  // The robots heard or expected, and whether each agrees (by id).
  const std::map<std::uint16_t, bool>& robots() const { return robots_; }
  std::vector<std::uint16_t> agreeing(bool agrees) const {
    std::vector<std::uint16_t> ids;
    for (const auto& [id, ok] : robots_) {
      if (ok == agrees) ids.push_back(id);
    }
    return ids;
  }

 private:
  EStopConfirmation(std::uint16_t agent_id, bool every, bool engaged, double listen_for_team_s)
      : robot_(agent_id), every_(every), engaged_(engaged), listen_for_team_s_(listen_for_team_s) {}
  bool concerns(std::uint16_t agent_id) const { return every_ || agent_id == robot_; }

  std::uint16_t robot_;
  bool every_;
  bool engaged_;
  double listen_for_team_s_;
  std::map<std::uint16_t, bool> robots_;  // robot → its latest status agrees
  std::set<std::uint16_t> exempt_;
};

}  // namespace dfcov::agent
