#pragma once
// Field-of-view ADF (1.6): an isotropic Gaussian (σ = sigma_x_m) times f_FOV (1.3)–(1.5),
// the product of two logistic functions that opens a cone of span φ around the heading.
#include "dfcov/controller/adf/adf.hpp"

namespace dfcov::ctrl {

// f_FOV and its gradient with respect to the pose (value in [0, 1]).
AdfSample fov_shape(const PreparedAdf& adf, const Vec2& q);
AdfSample fov_shape(const AdfParams& params, const Pose& pose, const Vec2& q);

double field_of_view_value(const PreparedAdf& adf, const Vec2& q);
AdfSample field_of_view_sample(const PreparedAdf& adf, const Vec2& q);

}  // namespace dfcov::ctrl
