#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "drives/axis_errors.hpp"
#include "processes/process_runner.hpp"

namespace dfcov::sim {

std::vector<std::string> axis_error_names(std::uint32_t bits) {
  static const std::pair<std::uint32_t, const char*> kNames[] = {
      {kAxisErrorInitializing, "INITIALIZING"},
      {kAxisErrorBadConfig, "BAD_CONFIG"},
      {kAxisErrorDrvFault, "DRV_FAULT"},
      {kAxisErrorMissingInput, "MISSING_INPUT"},
      {kAxisErrorWatchdogTimerExpired, "WATCHDOG_TIMER_EXPIRED"},
      {kAxisErrorEstopRequested, "ESTOP_REQUESTED"},
  };
  std::vector<std::string> names;
  std::uint32_t known = 0;
  for (const auto& [bit, name] : kNames) {
    known |= bit;
    if ((bits & bit) != 0) names.emplace_back(name);
  }
  if ((bits & ~known) != 0) names.emplace_back("OTHER");
  return names;
}

namespace {

nlohmann::json connectivity_of(const AgentOutcome& a) {
  const nlohmann::json lambda2 = std::isfinite(a.lambda2_estimate) ? nlohmann::json(a.lambda2_estimate) : nlohmann::json(nullptr);
  return {{"states_heard", a.connectivity_states},
          {"rounds_missed", a.consensus_rounds_missed},
          {"lambda2_estimate", lambda2}};
}

}  // namespace

std::string add_process_summary(const std::string& summary_path, const ProcessResult& result) {
  nlohmann::json j;
  {
    std::ifstream in(summary_path);
    if (!in) return "cannot read " + summary_path;
    j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded()) return "cannot parse " + summary_path;
  }
  nlohmann::json agents = nlohmann::json::object();
  long peak_rss_kb = 0;
  for (const AgentOutcome& a : result.agents) {
    nlohmann::json drives = nlohmann::json::array();
    for (std::size_t k = 0; k < a.axis_errors.size(); ++k) {
      drives.push_back({{"node", k + 1},
                        {"axis_state", a.axis_states[k]},
                        {"axis_error", a.axis_errors[k]},
                        {"control_mode", k < a.axis_control_modes.size() ? a.axis_control_modes[k] : 0u},
                        {"torque_control_s", k < a.axis_torque_control_s.size() ? a.axis_torque_control_s[k] : 0.0},
                        {"errors", axis_error_names(a.axis_errors[k])}});
    }
    agents[std::to_string(a.id)] = {{"killed", a.killed},
                                    {"dead", a.dead},
                                    {"dead_at_s", a.dead ? nlohmann::json(a.dead_at_s) : nlohmann::json(nullptr)},
                                    {"steps_done", a.steps_done},
                                    {"peak_rss_kb", a.peak_rss_kb},
                                    {"watchdog_trips", a.watchdog_trips},
                                    {"drives", drives},
                                    {"torque_mode", a.torque_mode},
                                    {"peak_wheel_torque_nm", a.peak_wheel_torque_nm},
                                    {"connectivity", connectivity_of(a)},
                                    {"scans", {{"sent", a.scans_sent}, {"used", a.scans_used}}},
                                    {"loop_overruns", a.loop_overruns},
                                    {"worst_cycle_us", a.worst_cycle_us},
                                    {"rejected_samples", a.rejected_samples},
                                    {"faults", a.faults}};
    peak_rss_kb = std::max(peak_rss_kb, a.peak_rss_kb);
  }
  j["processes"] = {{"domain_id", result.domain_id},
                    {"actuation", result.ideal_actuation ? "ideal" : "drives"},
                    {"agent_peak_rss_kb_max", peak_rss_kb},
                    {"secure", result.secure},
                    {"run_id", std::to_string(result.run_id)},  // a string: JSON readers lose bits past 2^53
                    {"realtime_lag_max_s", std::isfinite(result.realtime_lag_max_s)
                                               ? nlohmann::json(result.realtime_lag_max_s)
                                               : nlohmann::json(nullptr)},
                    {"world_link", {{"wrong_partition", result.world_wrong_partition},
                                    {"id_conflicts", result.world_id_conflicts}}},
                    {"agents", agents}};
  std::ofstream out(summary_path);
  if (!out) return "cannot write " + summary_path;
  out << j.dump(2) << '\n';
  return out ? std::string() : "error while writing " + summary_path;
}

}  // namespace dfcov::sim
