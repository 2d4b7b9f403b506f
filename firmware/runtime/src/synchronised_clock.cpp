#include "dfcov/runtime/synchronised_clock.hpp"

#include <sys/timex.h>
#include <time.h>

#include "dfcov/common/time_base.hpp"

namespace dfcov::runtime {

std::int64_t wall_since_epoch_ns() {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return (static_cast<std::int64_t>(now.tv_sec) - kEpochUnixS) * 1000000000LL + now.tv_nsec;
}

ClockSync read_clock_sync() {
  timex query{};
  query.modes = 0;
  const int state = ntp_adjtime(&query);
  ClockSync sync;
  sync.synchronised = state != -1 && state != TIME_ERROR && (query.status & STA_UNSYNC) == 0;
  sync.max_error_s = 1e-6 * static_cast<double>(query.maxerror);
  sync.estimated_error_s = 1e-6 * static_cast<double>(query.esterror);
  return sync;
}

}  // namespace dfcov::runtime
