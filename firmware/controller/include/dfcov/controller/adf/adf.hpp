#pragma once
// Evaluation of any ADF: value, analytic gradient in (x, y, θ), and the bounded window outside
// which the ADF is treated as zero. All per-agent work touches only the cells of the window.
#include "dfcov/common/geometry.hpp"
#include "dfcov/controller/adf/adf_params.hpp"

namespace dfcov::ctrl {

struct AdfSample {
  double value = 0.0;
  Vec3 gradient = Vec3::Zero();  // ∂d/∂p = [∂/∂x, ∂/∂y, ∂/∂θ]
};

// Value only (cheaper: used for neighbours' contributions and ground truth).
double adf_value(const AdfParams& params, const Pose& pose, const Vec2& q);

// Value and gradient with respect to the agent's pose.
AdfSample adf_sample(const AdfParams& params, const Pose& pose, const Vec2& q);

// World-coordinate box that contains the ADF's support (1.7).
Box adf_window(const AdfParams& params, const Pose& pose);

// How much the (window-truncated) ADF can change at any one cell when its pose moves:
// |δd| ≤ per_m·|Δq| + per_rad·|Δθ| + edge_value(|Δq|) (docs/framework.md §9.2).
struct AdfChangeBound {
  double per_m = 0.0;    // a Lipschitz constant of d in the position
  double per_rad = 0.0;  // … in the heading
};
AdfChangeBound adf_change_bound(const AdfParams& params);
// The largest value the truncated ADF has at a cell that its window can gain or lose when
// the position moves by at most reach_m (the jump at the window edge).
double adf_edge_value(const AdfParams& params, double reach_m);
// b: how much the ADF can change any one cell in a period in which its position moves at
// most reach_m and its heading at most turn_rad. Every agent computes the bound of itself and
// of its neighbours with this one function, so the two sides of a pair agree on it.
double adf_period_bound(const AdfParams& params, double reach_m, double turn_rad);

// An ADF at a pose with its per-placement constants worked out once, so a window pass does no
// trigonometry per cell. The hot loops prepare each placement once per tick.
struct PreparedAdf {
  AdfParams params{};
  Pose pose{};
  Box window{};
  double cos_theta = 1.0;
  double sin_theta = 0.0;
  double inv_sigma_x2 = 1.0;  // 1/σx² (FoV: its isotropic σ)
  double inv_sigma_y2 = 1.0;  // 1/σy² (FoV: the same)
  double cos_half_fov = 1.0;  // cos(φ/2)
  double sin_half_fov = 0.0;  // sin(φ/2)
};

PreparedAdf prepare_adf(const AdfParams& params, const Pose& pose);
double adf_value(const PreparedAdf& adf, const Vec2& q);
AdfSample adf_sample(const PreparedAdf& adf, const Vec2& q);

}  // namespace dfcov::ctrl

namespace dfcov {
struct GridSpec;
template <typename T>
class Span;
}  // namespace dfcov

namespace dfcov::ctrl {

// An ADF placed at a pose: what a neighbour's broadcast pose and parameters describe.
struct PlacedAdf {
  AdfParams params{};
  Pose pose{};
};

// Adds d_i to `coverage` (one value per cell) at every cell of the ADF's window.
// This is the cTDF contribution (1.9) exactly as the controller sees it.
void accumulate_adf(const GridSpec& grid, const PlacedAdf& adf, Span<double> coverage);

}  // namespace dfcov::ctrl
