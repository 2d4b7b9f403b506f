#pragma once
// What really happens: the team's cTDF over the whole map and the metrics of SYSTEM.md,
// computed from true poses. The controllers never see this.
#include <cstdint>
#include <memory>
#include <vector>

#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/agent_controller.hpp"

namespace dfcov::sim {

struct TruthMetrics {
  double xi = 0.0;                // ξ from the true cTDF (1.17)
  double covered_fraction = 0.0;  // share of weighted cells where the task is met (f(e) = 0)
  double min_pair_distance_m = 0.0;  // +inf with fewer than two agents
  // Signed distance of the agent nearest an obstacle surface (< 0: inside one); +inf without
  // obstacles. Filled in by the step recorder, which knows the obstacles' time.
  double min_obstacle_distance_m = 0.0;
  std::int32_t collisions = 0;    // pairs closer than the safety radius r
  std::int32_t obstacle_collisions = 0;  // agents closer than r_o to an obstacle surface
  // ξ and the covered share over the reachable cells only (centres outside every static
  // obstacle): what the team can be asked to cover. Equal to the above without obstacles.
  double xi_reachable = 0.0;
  double covered_fraction_reachable = 0.0;
};

class GroundTruth {
 public:
  GroundTruth(const GridSpec& grid, const ctrl::Mission& mission, const std::vector<float>& raster,
              double safety_m);

  // Time-varying tasks: advances the true information I to t_s and credits every covering
  // agent's sample (its pose at t_s held since the last step), exactly as (1.10)/(1.13).
  // held[k], when given and not null, may hold sample k's source's ADF evaluated at the pose
  // that sample ends (runner/sent_values.hpp): the same bits, without evaluating it again.
  void integrate(double t_s, const std::vector<ctrl::CoverageSample>& samples,
                 const std::vector<const ctrl::EvaluatedAdf*>& held = {});
  // The true I per cell into `out` (time-varying tasks; emptied otherwise). Reuses out's storage.
  void information_map(std::vector<double>& out) const;
  bool time_varying() const { return information_ != nullptr; }

  // Recomputes the cTDF from the ADFs that cover and the metrics from every body.
  TruthMetrics update(const std::vector<ctrl::PlacedAdf>& covering,
                      const std::vector<Vec2>& bodies);

  const GridSpec& grid() const { return grid_; }
  const std::vector<double>& coverage() const { return coverage_; }  // d per cell
  // Which cells count for the reachable metrics (map order); empty: every cell.
  void set_reachable(std::vector<bool> reachable);
  // d* per cell at the last update.
  std::vector<double> desired_map() const;

 private:
  GridSpec grid_;
  ctrl::CostParams cost_;
  double safety_m_;
  std::unique_ptr<ctrl::TaskField> task_;  // large: kept off the stack
  std::unique_ptr<ctrl::CoverageEstimate> information_;  // the true I, fed with every sample
  std::vector<double> coverage_;
  std::vector<double> desired_row_;  // d* of one map row, reused by every update
  std::vector<bool> reachable_;
};

}  // namespace dfcov::sim
