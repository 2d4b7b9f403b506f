#pragma once
// Dead reckoning from wheel positions: each update takes the wheels' absolute positions [rev]
// (wheel frame, mounting signs already removed) and moves the pose by the displacement since
// the previous update.
//
// Differential: the exact arc of the two wheel arcs (constant curvature between readings),
// straight-line limit when the turn is tiny. Mecanum: the body displacement of the forward
// kinematics, rotated into the world by the heading at the middle of the step.
#include <cstdint>

#include "dfcov/common/geometry.hpp"
#include "dfcov/common/status.hpp"
#include "dfcov/drive/base_kinematics.hpp"

namespace dfcov::drive {

class WheelOdometry {
 public:
  Status configure(const BaseGeometry& geometry);
  // The first reading after configure() only becomes the reference (there is no delta yet).
  // Non-finite positions: not_finite, counted, nothing changes.
  Status update(const WheelValues& wheel_positions_rev);
  // An absolute pose fix; the current wheel reading stays the reference.
  Status reset(const Pose& pose);

  const Pose& pose() const { return pose_; }
  bool has_reference() const { return has_reference_; }
  std::uint32_t updates() const { return updates_; }
  std::uint32_t rejected() const { return rejected_; }

 private:
  BaseGeometry geometry_{};
  bool configured_ = false;
  bool has_reference_ = false;
  WheelValues reference_rev_{};
  Pose pose_{};
  std::uint32_t updates_ = 0;
  std::uint32_t rejected_ = 0;
};

// sin(x)/x without the 0/0 (for |x| < 1e-4 the series; its error is below 1e-20).
double sinc(double x);

// The pose after moving `forward_m` along a circular arc that turns by `turn_rad`.
Pose advance_along_arc(const Pose& pose, double forward_m, double turn_rad);

}  // namespace dfcov::drive
