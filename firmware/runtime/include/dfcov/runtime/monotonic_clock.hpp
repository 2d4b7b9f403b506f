#pragma once
// The one clock the firmware's loops use: CLOCK_MONOTONIC, never stepped by NTP or the user.
#include <cstdint>

namespace dfcov::runtime {

std::int64_t monotonic_now_ns();
inline double monotonic_now_s() { return 1e-9 * static_cast<double>(monotonic_now_ns()); }

}  // namespace dfcov::runtime
