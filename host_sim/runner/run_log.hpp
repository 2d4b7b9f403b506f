#pragma once
// Everything a run records, in memory, for the output writers. Shared by every run mode.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "dfcov/common/geometry.hpp"
#include "world/ground_truth.hpp"
#include "world/true_connectivity.hpp"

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
  double energy = 0.0;          // E_i = ∫ uᵀRu dt so far (docs/framework.md §15)
  double speed_mps = 0.0;       // |velocity| of the true base
};

// The true graph at a logged step and every agent's own estimate of its λ2.
struct ConnectivityRow {
  double t_s = 0.0;
  ConnectivityTruth truth{};
  std::vector<double> lambda2_estimates;  // one per agent, scenario order; NaN: none (off, dead, process mode)
};

struct MapSnapshot {
  double t_s = 0.0;
  std::vector<double> desired;   // d* per cell
  std::vector<double> coverage;  // d per cell (true cTDF)
  std::vector<Pose> poses;       // one per agent, scenario order
  // Each agent's own estimate Î of the coverage delivered so far, per cell, scenario order, at
  // the same instant (in-process coverage tasks; empty where the run cannot see the estimates).
  std::vector<std::vector<double>> estimates;
};

struct RunLog {
  std::string mode;  // "in-process"
  std::int64_t steps = 0;
  double simulated_s = 0.0;
  double wall_time_s = 0.0;
  double setup_wall_s = 0.0;  // of wall_time_s, before the first step (building the team, in-process)
  std::vector<MetricsRow> metrics;
  std::vector<AgentRow> agents;
  std::vector<MapSnapshot> maps;
  std::vector<ConnectivityRow> connectivity;  // empty when the scenario has no graph (truth_connectivity_params)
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
  // E_i = ∫ uᵀR_i u dt is known: in-process, and in process mode with ideal actuation (the world
  // holds every command sent); not through drives, where it holds wheel set-points only.
  bool energy_known = true;
  std::int64_t messages_sent = 0;
  std::int64_t messages_lost = 0;
  std::int64_t messages_out_of_range = 0;
  // Every step, not only the logged ones (the safety invariant holds at every instant): the
  // closest any agent came to an obstacle surface (signed, < 0 inside; +inf without
  // obstacles), and how many agent-steps were closer than r_o.
  double min_obstacle_distance_m = std::numeric_limits<double>::infinity();
  std::int64_t obstacle_collision_agent_steps = 0;
  // In-process, with obstacles: per cell, how many agents believe it occupied (σ = 0 in their
  // own map) at the end of the run; empty otherwise.
  std::vector<double> believed_occupied;
};

}  // namespace dfcov::sim
