// When an AgentStatus has something to tell (docs/agent.md, "The loop" step 7). The status goes
// to the simulator and the operator's tools only; sent every tick, it was a reliable sample per
// robot and period that mostly repeated the last one. It now goes out when anything in it but its
// stamp and ξ_i has changed, and at least every kStatusRepeat_s, four times per AgentStatus
// deadline, so no reader ever misses the deadline of a robot that is alive.
#pragma once

#include "dfcov.h"

namespace dfcov::agent {

// A quarter of dds::kLivenessDeadline_s (checked where both are known, agent_loop.cpp).
inline constexpr double kStatusRepeat_s = 0.25;

// True when `now` tells something `last` did not: any field but time_s and local_error (which
// change every tick, and which a reader may see a quarter of a second late).
bool status_has_news(const dfcov_msg_AgentStatus& now, const dfcov_msg_AgentStatus& last);

}  // namespace dfcov::agent
