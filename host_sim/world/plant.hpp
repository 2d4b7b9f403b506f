#pragma once
// The ideal plant of the in-process mode: a command held for one period, integrated exactly
// (the controller library's own motion model, so prediction and plant agree).
#include "dfcov/controller/decide/motion_model.hpp"

namespace dfcov::sim {

inline Pose integrate_pose(const Pose& pose, const ctrl::Command& command, double period_s) {
  return ctrl::predict_pose(pose, command, period_s);
}

}  // namespace dfcov::sim
