#include "runner/step_recorder.hpp"

#include <algorithm>
#include <cmath>

namespace dfcov::sim {

namespace {

double safety_radius_m(const Scenario& scenario) {
  return scenario.agents.empty() ? 0.0 : scenario.agents.front().config.radii.safety_m;
}

}  // namespace

std::int64_t step_of(double t_s, double period_s) { return static_cast<std::int64_t>(std::llround(t_s / period_s)); }

StepRecorder::StepRecorder(const Scenario& scenario, RunLog& log)
    : scenario_(scenario),
      log_(log),
      truth_(scenario.grid, scenario.mission, scenario.density_raster, safety_radius_m(scenario)),
      total_steps_(step_of(scenario.duration_s, scenario.period_s)),
      coverage_task_(ctrl::is_time_varying(scenario.mission.task.kind)),
      connectivity_(truth_connectivity_params(scenario)),
      obstacles_(scenario.obstacles, scenario.grid.bounds()),
      reachable_(obstacles_.reachable_cells(scenario.grid)) {
  for (double t : scenario.task_map_times_s) map_steps_.push_back(step_of(t, scenario.period_s));
  truth_.set_reachable(reachable_);
}

void StepRecorder::retask(const ctrl::Mission& mission, const std::vector<float>& raster) {
  truth_ = GroundTruth(scenario_.grid, mission, raster, safety_radius_m(scenario_));
  truth_.set_reachable(reachable_);
  coverage_task_ = ctrl::is_time_varying(mission.task.kind);
  reset_xi0_ = true;
}

void StepRecorder::record(std::int64_t step, double t_s, const std::vector<TrueAgentState>& agents) {
  // The true information I: every covering agent's pose at t, held since the last step.
  if (coverage_task_) {
    samples_.clear();
    held_.clear();
    for (std::size_t i = 0; i < agents.size(); ++i) {
      if (!agents[i].covering) continue;
      const ctrl::AgentConfig& config = scenario_.agents[i].config;
      samples_.push_back({config.id, t_s, scenario_.period_s, {config.adf, agents[i].pose}});
      held_.push_back(agents[i].last_values);
    }
    truth_.integrate(t_s, samples_, held_);
  }
  // Every step, logged or not: no agent may come within r_o of an obstacle at any instant.
  all_bodies_.clear();
  for (const TrueAgentState& a : agents) all_bodies_.push_back(a.pose.position());
  const ObstacleClearance clearance = obstacles_.clearance(all_bodies_, t_s, scenario_.obstacle_radii.safety_m);
  log_.min_obstacle_distance_m = std::min(log_.min_obstacle_distance_m, clearance.min_distance_m);
  log_.obstacle_collision_agent_steps += clearance.collisions;

  const bool logged = step % scenario_.log_every_steps == 0 || step == total_steps_;
  const bool mapped = std::find(map_steps_.begin(), map_steps_.end(), step) != map_steps_.end();
  logged_ = logged;
  mapped_ = mapped;
  if (!logged && !mapped && !reset_xi0_) return;

  covering_.clear();
  bodies_.clear();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    bodies_.push_back(agents[i].pose.position());
    if (agents[i].covering) covering_.push_back({scenario_.agents[i].config.adf, agents[i].pose});
  }
  TruthMetrics m = truth_.update(covering_, bodies_);
  m.min_obstacle_distance_m = clearance.min_distance_m;
  m.obstacle_collisions = clearance.collisions;
  if (reset_xi0_) xi0_ = m.xi;
  reset_xi0_ = false;
  if (logged && connectivity_) {
    // A dead robot is no node of the graph: it neither relays nor tells.
    live_positions_.clear();
    ConnectivityRow row{t_s, {}, {}};
    for (const TrueAgentState& a : agents) {
      if (a.covering) live_positions_.push_back(a.pose.position());
      row.lambda2_estimates.push_back(a.lambda2_estimate);
    }
    row.truth = true_connectivity(*connectivity_, live_positions_);
    log_.connectivity.push_back(std::move(row));
  }
  if (logged) {
    log_.metrics.push_back({t_s, m, xi0_ > 0.0 ? m.xi / xi0_ : 0.0});
    for (std::size_t i = 0; i < agents.size(); ++i) {
      log_.agents.push_back({t_s, scenario_.agents[i].config.id, agents[i].pose, std::string(agents[i].mode), 0.0,
                             agents[i].energy, agents[i].speed_mps});
    }
  }
  if (mapped) {
    MapSnapshot snap{t_s, truth_.desired_map(), truth_.coverage(), {}, {}};
    for (const TrueAgentState& a : agents) snap.poses.push_back(a.pose);
    log_.maps.push_back(std::move(snap));
  }
}

}  // namespace dfcov::sim
