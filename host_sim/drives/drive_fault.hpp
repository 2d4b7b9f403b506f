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
//  - flood: a babbling node. The drive's transmitter sends one frame back to back, as fast as
//    the bus takes it (EmulatedAxisConfig::flood_period_s, 250 µs: a 500 kbit/s bus full of
//    8-byte frames): a copy of its heartbeat, under its own heartbeat id or under
//    EmulatedAxisConfig::flood_can_id. It still hears and acts, and its periodic frames go on.
//    On a real bus the flood's id wins arbitration against every higher id, which then never
//    gets onto the bus; vcan has no arbitration, so DriveBank emulates it: while an axis
//    floods with id F, no axis of the bank hears a frame with an id above F, nor sends one.
#include <cstdint>

namespace dfcov::sim {

enum class DriveFault : std::uint8_t { none = 0, silent, error, corrupt_frames, flood };

inline constexpr std::uint8_t kDriveFaultCount = 5;

// One bit per fault kind, for unions over several drives; none has no bit.
constexpr std::uint8_t fault_bit(DriveFault fault) {
  return fault == DriveFault::none ? 0 : static_cast<std::uint8_t>(1u << static_cast<unsigned>(fault));
}

const char* fault_name(DriveFault fault);

}  // namespace dfcov::sim
