#include "dfcov/monitor/names.hpp"

#include <cstdio>

#include "dfcov/agent/fault_bits.hpp"

namespace dfcov::monitor {

namespace {

// Upper case for the states an operator must act on.
const char* axis_state_word(std::uint8_t state) {
  switch (state) {
    case 0: return "off";
    case 1: return "bringup";
    case 2: return "run";
    case 3: return "FAULT";
    case 4: return "ESTOP";
    default: return "state?";
  }
}

const char* fault_reason_word(std::uint8_t reason) {
  switch (reason) {
    case 0: return "";
    case 1: return "bringup_timeout";
    case 2: return "drive_error";
    case 3: return "drive_silent";
    case 4: return "encoder_stale";
    case 5: return "watchdog_unverified";
    case 6: return "node_conflict";
    default: return "reason?";
  }
}

}  // namespace

std::string mode_name(std::uint8_t mode) {
  switch (mode) {
    case 0: return "coverage";
    case 1: return "stopped";
    case 2: return "waypoint";
    case 3: return "idle";
    default: return "mode?" + std::to_string(mode);
  }
}

std::string fault_names(std::uint32_t faults) {
  std::string text;
  for (unsigned bit = 0; bit < 32; ++bit) {
    const std::uint32_t mask = std::uint32_t{1} << bit;
    if ((faults & mask) == 0) continue;
    const char* name = nullptr;
    for (const agent::FaultBitName& f : agent::kFaultBitNames) {
      if (f.bit == mask) name = f.name;
    }
    if (!text.empty()) text += ',';
    text += name != nullptr ? std::string(name) : "bit" + std::to_string(bit);
  }
  return text.empty() ? "-" : text;
}

std::string drive_text(const DriveSample& drive) {
  std::string text = std::to_string(drive.node_id) + ":" + axis_state_word(drive.state);
  const std::string reason = fault_reason_word(drive.fault_reason);
  if (!reason.empty()) text += "/" + reason;
  if (drive.axis_error != 0) {
    char bits[16];
    std::snprintf(bits, sizeof bits, "/0x%08x", static_cast<unsigned>(drive.axis_error));
    text += bits;
  }
  return text;
}

std::string drives_text(const StatusSample& status) {
  std::string text;
  for (std::size_t i = 0; i < status.drive_count && i < kMaxDrives; ++i) {
    if (!text.empty()) text += ',';
    text += drive_text(status.drives[i]);
  }
  return text.empty() ? "-" : text;
}

}  // namespace dfcov::monitor
