#pragma once
// A fixed-rate loop on absolute deadlines (clock_nanosleep TIMER_ABSTIME), so the period does
// not drift with the work done in it. A cycle that ends after the next deadline is an overrun
// (F Prime's "slip"): it is counted, and the missed deadlines are skipped rather than run
// back to back, so a stall never turns into a burst of late ticks.
#include <cstdint>

namespace dfcov::runtime {

class PeriodicTimer {
 public:
  explicit PeriodicTimer(std::int64_t period_ns);

  // Sleeps until the next deadline; returns the deadline (monotonic ns) of the tick to run.
  std::int64_t wait_next();

  std::int64_t period_ns() const { return period_ns_; }
  std::uint64_t ticks() const { return ticks_; }
  std::uint64_t overruns() const { return overruns_; }
  std::uint64_t skipped_periods() const { return skipped_; }
  // The longest time from a deadline to the start of the following wait, i.e. one tick's
  // work plus its wake-up latency.
  std::int64_t worst_cycle_ns() const { return worst_cycle_ns_; }

 private:
  std::int64_t period_ns_;
  std::int64_t next_deadline_ns_ = 0;
  std::uint64_t ticks_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t skipped_ = 0;
  std::int64_t worst_cycle_ns_ = 0;
};

}  // namespace dfcov::runtime
