#pragma once
// An agent's configuration judged by ctrl::validate(AgentConfig), with each objection turned
// into a message at the key responsible.
#include <string>

#include "dfcov/controller/agent_controller.hpp"
#include "scenario/diagnostics.hpp"
#include "scenario/origin.hpp"

namespace dfcov::sim::scenario_read {

struct AgentCheckContext {
  std::string agent_path;  // "agents[2]"
  Place agent_place;
  // False when [time] or [collision] was wrong (already reported): rules that combine the
  // agent with them cannot be judged.
  bool timing_known = false;
  std::string period_path = "time.period_s";
  std::string safety_path = "collision.safety_m";
  std::string detection_path = "collision.detection_m";
};

// `config` is complete (period and radii filled in). The ADF has been judged by read_adf.
void check_agent(const ctrl::AgentConfig& config, const FieldOrigins& origins, bool adf_ok,
                 const AgentCheckContext& context, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
