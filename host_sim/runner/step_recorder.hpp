#pragma once
// What both run modes record at every step, from the true state: the true information I
// (time-varying tasks), and when due the metrics and agent rows of the log and the task-map
// snapshots. A retask makes the truth follow the new task, and ξ/ξ0 is measured from its start.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dfcov/controller/agent_controller.hpp"
#include "runner/run_log.hpp"
#include "scenario/scenario.hpp"
#include "world/ground_truth.hpp"
#include "world/obstacle_world.hpp"

namespace dfcov::sim {

// One agent as the world sees it at a step, in scenario order.
struct TrueAgentState {
  Pose pose{};
  bool covering = true;  // alive: its ADF counts in the coverage, its samples in I
  std::string_view mode;  // read during record() only
  // The agent's own λ̂2 (connectivity enabled), NaN when it has none.
  double lambda2_estimate = std::numeric_limits<double>::quiet_NaN();
  double energy = 0.0;  // E_i = ∫ uᵀRu dt up to now (docs/framework.md §15)
  double speed_mps = 0.0;  // |velocity| of the plant
  // The agent's ADF evaluated at its pose of the last step, when the runner has it
  // (runner/sent_values.hpp); read during record() only.
  const ctrl::EvaluatedAdf* last_values = nullptr;
};

class StepRecorder {
 public:
  StepRecorder(const Scenario& scenario, RunLog& log);

  // From the next record() on, the truth follows `mission` (its raster, when not empty).
  void retask(const ctrl::Mission& mission, const std::vector<float>& raster);
  // The state at t_s = step · period, before this step's commands. `agents` in scenario order.
  void record(std::int64_t step, double t_s, const std::vector<TrueAgentState>& agents);
  bool coverage_task() const { return coverage_task_; }
  // Whether the last record() wrote log rows (their agent rows are the last agents.size()).
  bool logged() const { return logged_; }
  // Whether the last record() took a map snapshot (it is then log.maps.back()).
  bool mapped() const { return mapped_; }
  // The true I per cell into `out` (time-varying tasks; emptied otherwise).
  void information_map(std::vector<double>& out) const { truth_.information_map(out); }

 private:
  const Scenario& scenario_;
  RunLog& log_;
  GroundTruth truth_;
  std::vector<std::int64_t> map_steps_;
  std::int64_t total_steps_ = 0;
  bool coverage_task_ = false;
  bool reset_xi0_ = true;
  bool logged_ = false;
  bool mapped_ = false;
  double xi0_ = 0.0;
  std::vector<ctrl::CoverageSample> samples_;
  std::vector<const ctrl::EvaluatedAdf*> held_;  // samples_[k]'s source's last values, or null
  std::vector<ctrl::PlacedAdf> covering_;
  std::vector<Vec2> bodies_;
  // The parameters of the true graph; unset when the scenario has none.
  std::optional<ctrl::ConnectivityParams> connectivity_;
  std::vector<Vec2> live_positions_;
  // The obstacles at any instant, and the cells outside every static one.
  ObstacleWorld obstacles_;
  std::vector<bool> reachable_;
  std::vector<Vec2> all_bodies_;
};

std::int64_t step_of(double t_s, double period_s);

}  // namespace dfcov::sim
