#pragma once
// What dfmonitor keeps of a robot's AgentPose and AgentStatus, as plain structs: the table and
// its formatting need no DDS (from_msg.hpp converts the wire types).
#include <array>
#include <cstddef>
#include <cstdint>

namespace dfcov::monitor {

// Per-axis entries an AgentStatus can carry (idl/dfcov.idl kMaxDrives).
inline constexpr std::size_t kMaxDrives = 4;
// StatusSample.clock_error_us of a clock that is not synchronised (idl/dfcov.idl kClockErrorUnknown).
inline constexpr std::uint32_t kClockErrorUnknown = 0xffffffffu;

struct PoseSample {
  std::uint16_t agent_id = 0;
  double time_s = 0.0;  // the agent's stamp (simulated time in lockstep)
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
  std::uint8_t mode = 0;  // switching_policy.hpp Mode
};

struct DriveSample {
  std::uint8_t node_id = 0;
  std::uint8_t state = 0;         // drive/axis_driver.hpp AxisState
  std::uint8_t fault_reason = 0;  // drive/axis_driver.hpp FaultReason
  std::uint32_t axis_error = 0;   // the drive's own error bits
};

struct StatusSample {
  std::uint16_t agent_id = 0;
  double time_s = 0.0;
  std::uint8_t mode = 0;
  double local_error = 0.0;  // ξ_i
  std::uint32_t loop_overruns = 0;
  std::uint32_t worst_cycle_us = 0;  // the agent's longest tick since start
  std::uint32_t faults = 0;  // agent/fault_bits.hpp
  std::uint32_t rejected_samples = 0;
  std::uint32_t controller_errors = 0;
  std::uint32_t mission_id = 0;      // the mission it runs, 0 before the first
  std::uint32_t clock_error_us = 0;  // its clock's error bound; kClockErrorUnknown: not synchronised
  std::uint8_t drive_count = 0;  // ≤ kMaxDrives in a sample the table accepts
  std::array<DriveSample, kMaxDrives> drives{};
};

}  // namespace dfcov::monitor
