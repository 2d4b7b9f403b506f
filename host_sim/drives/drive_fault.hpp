#pragma once
// Faults the simulator can inject into an emulated drive, to test the firmware's reaction.
//  - silent: a dead CAN transceiver. The drive neither receives nor transmits; its motor keeps
//    doing what it did, and — because nothing feeds it any more — its own watchdog stops it
//    after its watchdog timeout if it was in closed loop with the watchdog enabled. Nothing
//    else stops it: with the watchdog off (the factory setting) it runs on.
//  - error: a gate-driver fault. DRV_FAULT (0x20) is raised, the axis goes idle and the motor
//    coasts down; heartbeats report it. While the fault is injected Clear_Errors cannot clear
//    it (the hardware still reports it); after clear_fault() a Clear_Errors does.
//  - corrupt_frames: the drive still acts on what it receives, but every periodic frame it
//    transmits is malformed — heartbeats 5 bytes long with garbage bytes; encoder estimates
//    alternately truncated to 4 bytes and full length with a NaN velocity — so each one must
//    be rejected (and counted) by the firmware's decoder.
#include <cstdint>

namespace dfcov::sim {

enum class DriveFault : std::uint8_t { none = 0, silent, error, corrupt_frames };

inline constexpr std::uint8_t kDriveFaultCount = 4;

// One bit per fault kind, for unions over several drives; none has no bit.
constexpr std::uint8_t fault_bit(DriveFault fault) {
  return fault == DriveFault::none ? 0 : static_cast<std::uint8_t>(1u << static_cast<unsigned>(fault));
}

const char* fault_name(DriveFault fault);

}  // namespace dfcov::sim
