#include "dfcov/runtime/periodic_timer.hpp"

#include <time.h>

#include <cerrno>

#include "dfcov/runtime/monotonic_clock.hpp"

namespace dfcov::runtime {

PeriodicTimer::PeriodicTimer(std::int64_t period_ns) : period_ns_(period_ns > 0 ? period_ns : 1) {}

std::int64_t PeriodicTimer::wait_next() {
  const std::int64_t now_ns = monotonic_now_ns();
  if (ticks_ == 0) {
    next_deadline_ns_ = now_ns;
  } else {
    const std::int64_t cycle_ns = now_ns - (next_deadline_ns_ - period_ns_);
    if (cycle_ns > worst_cycle_ns_) worst_cycle_ns_ = cycle_ns;
    if (now_ns > next_deadline_ns_) {
      ++overruns_;
      const std::int64_t missed = (now_ns - next_deadline_ns_) / period_ns_;
      skipped_ += static_cast<std::uint64_t>(missed);
      next_deadline_ns_ += missed * period_ns_;
    }
  }
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(next_deadline_ns_ / 1000000000LL);
  deadline.tv_nsec = static_cast<long>(next_deadline_ns_ % 1000000000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
  const std::int64_t this_deadline_ns = next_deadline_ns_;
  next_deadline_ns_ += period_ns_;
  ++ticks_;
  return this_deadline_ns;
}

}  // namespace dfcov::runtime
