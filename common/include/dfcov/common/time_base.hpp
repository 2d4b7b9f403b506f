#pragma once
// The robots' shared time base (docs/time-base.md). On real robots every stamp is the
// synchronised wall clock (CLOCK_REALTIME, disciplined by chrony or PTP) counted from kEpochUnixS,
// so the numbers stay small enough for a double to keep nanoseconds; in a simulation it is the
// simulator's time.
#include <cmath>
#include <cstdint>

namespace dfcov {

// 2026-01-01T00:00:00Z: the zero of the robots' wall-clock time base, in Unix seconds.
inline constexpr std::int64_t kEpochUnixS = 1767225600;

// A Mission id may be at most this many seconds ahead of the robot's clock: ids are issue
// seconds (the launcher's) or small counts (the simulator's), so a forged id near 2³² is
// refused instead of locking every later mission out; a forged id just inside the lead can
// hold later ones off for at most this long.
inline constexpr double kMissionIdLeadS = 60.0;

// Whether a robot whose clock reads now_s may take a Mission numbered `mission_id`.
inline bool mission_id_within_lead(std::uint32_t mission_id, double now_s) {
  // Whole seconds of now: an id issued in second k is fine all through second k − 60. A clock
  // before the epoch, or not a number, counts as 0.
  const double now_whole_s = now_s >= 0.0 ? std::floor(now_s) : 0.0;
  return static_cast<double>(mission_id) <= now_whole_s + kMissionIdLeadS;
}

}  // namespace dfcov
