#pragma once
// ODrive 0.6 axis error bits (ODrive's ODrive.Error enum) that the emulated drives raise. The
// firmware reads them out of the heartbeat, so the values are ODrive's, not ours.
#include <cstdint>

namespace dfcov::sim {

inline constexpr std::uint32_t kAxisErrorInitializing = 0x00000001;
inline constexpr std::uint32_t kAxisErrorBadConfig = 0x00000010;  // closed loop asked in an unsupported mode
inline constexpr std::uint32_t kAxisErrorDrvFault = 0x00000020;   // gate driver fault (DriveFault::error)
inline constexpr std::uint32_t kAxisErrorMissingInput = 0x00000040;
inline constexpr std::uint32_t kAxisErrorWatchdogTimerExpired = 0x01000000;
inline constexpr std::uint32_t kAxisErrorEstopRequested = 0x02000000;

}  // namespace dfcov::sim
