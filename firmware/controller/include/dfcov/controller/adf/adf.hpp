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
