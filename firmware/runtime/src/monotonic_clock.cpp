#include "dfcov/runtime/monotonic_clock.hpp"

#include <time.h>

namespace dfcov::runtime {

std::int64_t monotonic_now_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000LL + now.tv_nsec;
}

}  // namespace dfcov::runtime
