#pragma once
// Everything a run records, in memory, for the output writers. Shared by every run mode.
#include <cstdint>
#include <string>
#include <vector>

#include "dfcov/common/geometry.hpp"
#include "world/ground_truth.hpp"

namespace dfcov::sim {

struct MetricsRow {
  double t_s = 0.0;
  TruthMetrics truth{};
  double xi_norm = 0.0;  // ξ/ξ(0)
};

struct AgentRow {
  double t_s = 0.0;
  std::uint16_t id = 0;
  Pose pose{};
  std::string mode;  // "coverage", "waypoint", "idle", "stopped", "dead"
  double estimate_error = 0.0;  // max_q |min(Î, C*) − min(I, C*)|/C*: the agent's task-map error
};

struct MapSnapshot {
  double t_s = 0.0;
  std::vector<double> desired;   // d* per cell
  std::vector<double> coverage;  // d per cell (true cTDF)
  std::vector<Pose> poses;       // one per agent, scenario order
};

struct RunLog {
  std::string mode;  // "in-process"
  std::int64_t steps = 0;
  double simulated_s = 0.0;
  double wall_time_s = 0.0;
  std::vector<MetricsRow> metrics;
  std::vector<AgentRow> agents;
  std::vector<MapSnapshot> maps;
  std::vector<std::uint16_t> agent_ids;          // scenario order
  std::vector<std::int64_t> controller_errors;   // ticks that returned an error, per agent
  // In-process only: ticks, and ticks whose step the step guard or the descent check shortened.
  std::int64_t ticks = 0;
  std::int64_t ticks_guarded = 0;
  std::int64_t ticks_descent_shortened = 0;
  double estimate_max_excess = 0.0;  // largest Î − I over agents, cells and logged steps (must stay ≤ 0)
  // False in process mode: the agents' estimates stay inside the dfagents, so estimate_error,
  // estimate_max_excess and the message counters are not measured (written empty / null).
  bool inside_view = true;
  std::int64_t messages_sent = 0;
  std::int64_t messages_lost = 0;
  std::int64_t messages_out_of_range = 0;
};

}  // namespace dfcov::sim
