#pragma once
// Consensus states that arrive early wait for the round they belong to. In a synchronous round
// every agent combines its neighbours' states of the previous round; a neighbour that already
// ran the current round (its I/O thread was quicker) must not lend its newer state to this
// one, or the result would depend on thread timing. So a state stamped at or after the round
// being run is held, and handed over in the first round stamped after it. Restricted code.
#include <cstddef>

#include "dfcov/common/fixed_vector.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/connect/lambda2_estimator.hpp"

namespace dfcov::agent {

class RoundHoldback {
 public:
  // True when a state stamped message_time_s takes part in the round at round_time_s.
  static bool due(double message_time_s, double round_time_s);

  // Keeps the newest state per source. Full (more early senders than kMaxNeighbours): the
  // stalest is dropped; true when one was.
  bool hold(const ctrl::ConnectivityMessage& message);
  // One held state due at round_time_s, removed from the holdback; false when none is.
  bool release(double round_time_s, ctrl::ConnectivityMessage& out);
  std::size_t size() const { return held_.size(); }

 private:
  FixedVector<ctrl::ConnectivityMessage, ctrl::kMaxNeighbours> held_{};
};

}  // namespace dfcov::agent
