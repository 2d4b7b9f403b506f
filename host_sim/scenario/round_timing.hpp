#pragma once
// When the simulated radio delivers connectivity messages (docs/scenario-format.md,
// [connectivity]). The loader needs it to judge message_timeout_s against the delay, the
// in-process runner to schedule the rounds: one rule, here.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace dfcov::sim {

struct RoundTiming {
  double round_s = 0.0;                 // T/R: rounds are this far apart
  std::int64_t delivery_rounds = 1;     // a message sent in round n is handed over in round n + this
  double age_on_arrival_s() const { return static_cast<double>(delivery_rounds) * round_s; }
};

// A round's messages arrive at the next round at the earliest (they carry the state that
// round produced); a comms delay postpones them by whole rounds, rounded up, because a
// receiver only takes messages in at the start of its rounds.
inline RoundTiming round_timing(double period_s, std::int32_t rounds_per_period, double delay_s) {
  RoundTiming t;
  t.round_s = period_s / static_cast<double>(std::max<std::int32_t>(1, rounds_per_period));
  // The small allowance keeps a delay of exactly k rounds, as written, at k.
  const double delay_rounds = std::ceil(delay_s / t.round_s - 1e-9);
  t.delivery_rounds = 1 + static_cast<std::int64_t>(std::max(0.0, delay_rounds));
  return t;
}

}  // namespace dfcov::sim
