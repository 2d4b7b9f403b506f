#pragma once
// The wall clock that robots on different hosts share (docs/time-base.md): CLOCK_REALTIME from
// dfcov's epoch, and what the kernel's time discipline says of its error.
#include <cstdint>

namespace dfcov::runtime {

// CLOCK_REALTIME − kEpochUnixS, in ns.
std::int64_t wall_since_epoch_ns();

struct ClockSync {
  bool synchronised = false;  // the kernel's clock is disciplined (not STA_UNSYNC, not TIME_ERROR)
  double max_error_s = 0.0;   // the kernel's bound on its error (timex.maxerror)
  double estimated_error_s = 0.0;  // its estimate (timex.esterror)
};

// ntp_adjtime(2) with no changes: a query that needs no privilege and does not block.
ClockSync read_clock_sync();

}  // namespace dfcov::runtime
