#pragma once
// A robot's speed from two successive AgentPose samples: AgentPose carries no velocity, and the
// distance over the agents' own stamps (not arrival times) is immune to DDS delivery jitter.
#include "dfcov/monitor/samples.hpp"

namespace dfcov::monitor {

// |Δposition| / Δt between `earlier` and `later` by their stamps; NaN when Δt is not positive or
// anything is not finite (a repeated stamp, an agent restarted with its clock at zero).
double speed_mps(const PoseSample& earlier, const PoseSample& later);

}  // namespace dfcov::monitor
