#pragma once
// Where a command held for one period takes the agent: straight line for a single
// integrator, the exact arc for a unicycle. The controller predicts with it; the in-process
// simulator's ideal plant is the same model.
#include "dfcov/controller/decide/input_mapping.hpp"

namespace dfcov::ctrl {

Pose predict_pose(const Pose& pose, const Command& command, double period_s);

}  // namespace dfcov::ctrl
