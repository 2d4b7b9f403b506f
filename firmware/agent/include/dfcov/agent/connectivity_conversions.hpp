#pragma once
// dfcov_msg_ConnectivityState (idl/dfcov.idl) ↔ ctrl::ConnectivityMessage, and the checks a
// received state passes before it reaches the λ2 estimator (docs/agent.md, "Rejection rules").
#include <cstdint>

#include "dfcov.h"
#include "dfcov/agent/input_verdict.hpp"
#include "dfcov/controller/connect/lambda2_estimator.hpp"

namespace dfcov::agent {

ctrl::ConnectivityMessage from_msg(const dfcov_msg_ConnectivityState& m);
dfcov_msg_ConnectivityState to_msg(const ctrl::ConnectivityMessage& c);

bool all_finite(const dfcov_msg_ConnectivityState& m);

// What the message says by itself: not_finite (any number), bad_params (source id 0, which no
// estimator has), own_id, else accepted. Stamps and the sender's standing are the neighbour
// table's to judge.
Verdict connectivity_verdict(const dfcov_msg_ConnectivityState& m, std::uint16_t own_id);

// The verdict of the estimator's answer to receive_connectivity().
Verdict connectivity_verdict(Status received);

}  // namespace dfcov::agent
