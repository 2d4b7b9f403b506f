#pragma once
// A bound on how much a neighbour's ADF can change one cell in one period, by the cell's
// distance from the neighbour (docs/framework.md §9.2). adf_period_bound is the largest change
// at any cell; this one follows the ADF's decay, so a cell far from the neighbour, or close
// to its centre where the ADF is flat, is charged for little.
#include <array>
#include <cmath>
#include <cstdint>

#include "dfcov/controller/adf/adf_params.hpp"

namespace dfcov::ctrl {

inline constexpr std::size_t kDistanceBoundBins = 64;

class AdfDistanceBound {
 public:
  // For an ADF whose position moves at most reach_m and whose heading turns at most turn_rad
  // in the period; cell_m is the grid's, for the window edge. Kinds with no radial form (a
  // rotated anisotropic Gaussian, the polynomial ADF) get adf_period_bound at every distance.
  void set(const AdfParams& params, double reach_m, double turn_rad, double cell_m);
  // Whether set() was called with these inputs (the bound does not depend on the pose, so a
  // team of identical robots shares one).
  bool made_for(const AdfParams& params, double reach_m, double turn_rad, double cell_m) const;
  // The bound at a cell whose centre is (dx, dy) from the ADF's position.
  double at(double dx_m, double dy_m) const {
    if (!radial_) return largest_;
    double b = bin_value(std::sqrt(dx_m * dx_m + dy_m * dy_m));
    if (std::fmax(std::fabs(dx_m), std::fabs(dy_m)) >= edge_from_m_) b += edge_value_;
    return std::fmin(b, largest_);
  }
  // The largest bound over cells whose distance from the position is within [lo, hi] and whose
  // offset is at most linf_hi along either axis.
  double over(double lo_m, double hi_m, double linf_hi_m) const;
  // adf_period_bound: the bound at the worst cell.
  double largest() const { return largest_; }

 private:
  double bin_value(double rho_m) const {
    const double bin = std::fmin(rho_m * per_bin_, static_cast<double>(kDistanceBoundBins - 1));
    return by_distance_[static_cast<std::size_t>(bin)];
  }

  AdfParams params_{};
  double reach_m_ = -1.0;
  double turn_rad_ = -1.0;
  double cell_m_ = -1.0;
  double peak_m_ = 0.0;        // where the bound is largest (its plateau holds it)
  double largest_ = 0.0;
  bool radial_ = false;
  double per_bin_ = 0.0;       // 1 / the bins' width in metres
  double edge_from_m_ = 0.0;   // cells this far out (∞-norm) may cross the window's edge
  double edge_value_ = 0.0;    // … and jump by at most this much there
  std::array<double, kDistanceBoundBins> by_distance_{};  // the bound's largest value over each bin
};

}  // namespace dfcov::ctrl
