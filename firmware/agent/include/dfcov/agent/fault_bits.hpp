#pragma once
// AgentStatus.faults: one bit per condition, set while it holds (recomputed every tick).
#include <cstdint>

namespace dfcov::agent {

enum FaultBit : std::uint32_t {
  kFaultBaseUnhealthy = 1u << 0,     // an axis is not running (bring-up, fault, estop, off)
  kFaultNoMission = 1u << 1,         // no valid mission yet: the controller is not ticking
  kFaultControllerError = 1u << 2,   // the controller's tick refused its input (stop command sent)
  kFaultMissionRejected = 1u << 3,   // the latest Mission received could not be decoded/applied
  kFaultCanTransmit = 1u << 4,       // the bus refused frames in this tick
  kFaultDdsPublish = 1u << 5,        // a publish of this tick failed
  kFaultLoopOverrun = 1u << 6,       // monotonic clock: this tick started after its deadline
  kFaultEStop = 1u << 7,             // an operator's EStop holds the robot (docs/agent.md, "E-stop")
  // A robot with mass whose wheel speeds are not all fresh: its velocity is unknown, so the
  // base is held still (docs/agent.md, "Robots with mass").
  kFaultVelocityUnknown = 1u << 8,
  // Another participant publishes under an agent id that a writer still on the network holds
  // (ours or a neighbour's): two robots share an id, or someone impersonates one. Set from the
  // first one found on (docs/agent.md, "Input checks").
  kFaultIdConflict = 1u << 9,
  // fewer than comms.wait_for_neighbours others have ever been heard: held still, since the safety
  // guard cannot keep clear of a body it does not know (docs/agent.md, "Waiting for the team").
  kFaultTeamIncomplete = 1u << 10,
  // Monotonic: ticks kept coming late (OverrunPolicy): held still until they come on time again
  // (docs/agent.md, "Overruns").
  kFaultOverrunHold = 1u << 11,
  // Wall time base: the kernel reports the clock unsynchronised, or its error bound above
  // loop.max_clock_error_s: held still (docs/time-base.md).
  kFaultClockUntrusted = 1u << 12,
};

// The name of each bit, for logs and the operator's monitor (dfmonitor): one table, beside the
// bits, so a new bit cannot be added without its name.
struct FaultBitName {
  std::uint32_t bit;
  const char* name;
};

inline constexpr FaultBitName kFaultBitNames[] = {
    {kFaultBaseUnhealthy, "base_unhealthy"},
    {kFaultNoMission, "no_mission"},
    {kFaultControllerError, "controller_error"},
    {kFaultMissionRejected, "mission_rejected"},
    {kFaultCanTransmit, "can_transmit"},
    {kFaultDdsPublish, "dds_publish"},
    {kFaultLoopOverrun, "loop_overrun"},
    {kFaultEStop, "estop"},
    {kFaultVelocityUnknown, "velocity_unknown"},
    {kFaultIdConflict, "id_conflict"},
    {kFaultTeamIncomplete, "team_incomplete"},
    {kFaultOverrunHold, "overrun_hold"},
    {kFaultClockUntrusted, "clock_untrusted"},
};

}  // namespace dfcov::agent
