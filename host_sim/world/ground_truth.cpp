#include "world/ground_truth.hpp"

#include <algorithm>
#include <limits>

#include "dfcov/controller/task/penalty_kernel.hpp"

namespace dfcov::sim {

GroundTruth::GroundTruth(const GridSpec& grid, const ctrl::Mission& mission,
                         const std::vector<float>& raster, double safety_m)
    : grid_(grid), cost_(mission.cost), safety_m_(safety_m),
      task_(std::make_unique<ctrl::TaskField>()), coverage_(grid.cell_count(), 0.0),
      desired_row_(static_cast<std::size_t>(grid.cols), 0.0) {
  // The scenario loader has validated all of this; a failure here is a programming error.
  (void)task_->configure(grid);
  (void)task_->set_task(mission.task);
  if (!raster.empty()) (void)task_->set_raster(Span<const float>(raster.data(), raster.size()));
  if (ctrl::is_time_varying(mission.task.kind)) {
    information_ = std::make_unique<ctrl::CoverageEstimate>();
    (void)information_->configure(grid, mission.task.decay_rate_per_s, mission.task.required_coverage);
    task_->attach_estimate(information_.get());
  }
}

void GroundTruth::integrate(double t_s, const std::vector<ctrl::CoverageSample>& samples,
                            const std::vector<const ctrl::EvaluatedAdf*>& held) {
  if (!information_) return;
  (void)information_->advance_to(t_s);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    (void)information_->add_sample(samples[k], k < held.size() ? held[k] : nullptr);
  }
}

void GroundTruth::set_reachable(std::vector<bool> reachable) {
  // Every cell reachable is kept as none listed, so that update() skips the per-cell look-up.
  const bool every_cell = std::find(reachable.begin(), reachable.end(), false) == reachable.end();
  reachable_ = every_cell ? std::vector<bool>{} : std::move(reachable);
}

void GroundTruth::information_map(std::vector<double>& out) const {
  if (!information_) {
    out.clear();
    return;
  }
  out.resize(grid_.cell_count());
  information_->values_row(0, static_cast<std::int32_t>(out.size()), out.data());
}

TruthMetrics GroundTruth::update(const std::vector<ctrl::PlacedAdf>& covering,
                                 const std::vector<Vec2>& bodies) {
  std::fill(coverage_.begin(), coverage_.end(), 0.0);
  const Span<double> cells(coverage_.data(), coverage_.size());
  for (const ctrl::PlacedAdf& adf : covering) ctrl::accumulate_adf(grid_, adf, cells);

  TruthMetrics m;
  std::size_t met = 0;
  std::size_t reachable = 0;
  std::size_t met_reachable = 0;
  // A row at a time with the controller's own penalty kernels (the same f, bit for bit, as
  // cell_cost), since this pass covers the whole map at every metrics sample.
  const bool every_cell_reachable = reachable_.empty();
  const bool coverage_task = information_ != nullptr;
  ctrl::dispatch_penalty(cost_, [&](const auto& penalty) {
    for (std::int32_t row = 0; row < grid_.rows; ++row) {
      task_->desired_row(row, 0, grid_.cols, desired_row_.data());
      const std::size_t first = grid_.index(0, row);
      const double* desired = desired_row_.data();
      const double* coverage = coverage_.data() + first;
      if (every_cell_reachable) {
        // A row's sum in any order (this file is built with -fopenmp-simd), so the pass over the
        // whole map vectorises; rows are added in order.
        double row_xi = 0.0;
        std::size_t row_met = 0;
#pragma omp simd reduction(+ : row_xi, row_met)
        for (std::int32_t col = 0; col < grid_.cols; ++col) {
          const double cost = penalty.cost(desired[col], coverage[col]);
          row_xi += cost;
          // Deployment: met where d ≥ d* now; coverage tasks: where enough has been gathered.
          row_met += (coverage_task ? desired[col] == 0.0 : cost == 0.0) ? 1 : 0;
        }
        m.xi += row_xi;
        met += row_met;
        continue;
      }
      for (std::int32_t col = 0; col < grid_.cols; ++col) {
        const std::size_t cell = first + static_cast<std::size_t>(col);
        const double cost = penalty.cost(desired[col], coverage[col]);
        m.xi += cost;
        const bool cell_met = coverage_task ? desired[col] == 0.0 : cost == 0.0;
        if (cell_met) ++met;
        if (!reachable_[cell]) continue;
        ++reachable;
        m.xi_reachable += cost;
        if (cell_met) ++met_reachable;
      }
    }
    return 0;
  });
  if (every_cell_reachable) {  // the same sums
    m.xi_reachable = m.xi;
    reachable = grid_.cell_count();
    met_reachable = met;
  }
  m.xi *= grid_.cell_area_m2();
  m.xi_reachable *= grid_.cell_area_m2();
  m.covered_fraction = static_cast<double>(met) / static_cast<double>(grid_.cell_count());
  m.covered_fraction_reachable =
      reachable > 0 ? static_cast<double>(met_reachable) / static_cast<double>(reachable) : 1.0;

  m.min_pair_distance_m = std::numeric_limits<double>::infinity();
  m.min_obstacle_distance_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    for (std::size_t j = i + 1; j < bodies.size(); ++j) {
      const double d = (bodies[i] - bodies[j]).norm();
      m.min_pair_distance_m = std::min(m.min_pair_distance_m, d);
      if (d <= safety_m_) ++m.collisions;
    }
  }
  return m;
}

std::vector<double> GroundTruth::desired_map() const {
  std::vector<double> out(grid_.cell_count());
  for (std::int32_t row = 0; row < grid_.rows; ++row) {
    for (std::int32_t col = 0; col < grid_.cols; ++col) {
      const std::size_t cell = grid_.index(col, row);
      out[cell] = task_->desired(cell, grid_.cell_centre(col, row));
    }
  }
  return out;
}

}  // namespace dfcov::sim
