#pragma once
// Helpers of the emulated-drive tests: command frames (tests/support/can_frames.hpp), a sink
// that records everything, and counts by command. Include before dfcov_test.hpp.
#include <cstdint>
#include <vector>

#include "can_frames.hpp"
#include "dfcov/common/can/odrive_can_simple.hpp"
#include "dfcov/drive/odrive_sdo.hpp"
#include "drives/emulated_axis.hpp"

namespace dfcov::sim::test {

class RecordingSink final : public FrameSink {
 public:
  void send(const can::Frame& frame, double at_s) override { frames.push_back(TimedFrame{frame, at_s}); }
  std::size_t count(std::uint8_t node_id, can::CommandId command) const {
    std::size_t n = 0;
    for (const TimedFrame& f : frames) n += f.frame.id == can::frame_id(node_id, command) ? 1 : 0;
    return n;
  }
  // The last frame of that id, or nullptr.
  const TimedFrame* last(std::uint8_t node_id, can::CommandId command) const {
    for (auto it = frames.rbegin(); it != frames.rend(); ++it) {
      if (it->frame.id == can::frame_id(node_id, command)) return &*it;
    }
    return nullptr;
  }
  std::vector<TimedFrame> frames;
};

using dfcov::test::bare_command;
using dfcov::test::set_axis_state;
using dfcov::test::set_controller_mode;
using dfcov::test::set_input_vel;

// Endpoint accesses (RxSdo) as the firmware sends them.
inline can::Frame endpoint_access(std::uint8_t node, drive::SdoOpcode opcode, std::uint16_t endpoint,
                                  std::uint32_t value = 0) {
  drive::SdoMessage m;
  m.node_id = node;
  m.opcode = opcode;
  m.endpoint_id = endpoint;
  m.value = value;
  can::Frame frame;
  (void)drive::encode_sdo(m, frame);
  return frame;
}

// What the firmware's bring-up does first: the watchdog's timeout, then its enable flag. A real
// drive (and the emulation) ships with it off.
inline void enable_watchdog(EmulatedAxis& axis, double timeout_s, double at_s) {
  (void)axis.on_frame(endpoint_access(axis.node_id(), drive::SdoOpcode::write, drive::kEndpointWatchdogTimeout,
                                      drive::sdo_value_of(static_cast<float>(timeout_s))),
                      at_s);
  (void)axis.on_frame(endpoint_access(axis.node_id(), drive::SdoOpcode::write, drive::kEndpointEnableWatchdog, 1),
                      at_s);
}

inline EmulatedAxisConfig axis_config(std::uint8_t node) {
  EmulatedAxisConfig config;
  config.node_id = node;
  config.motor.tau_s = 0.05;
  config.motor.accel_limit_revps2 = 1000.0;  // knee a·τ = 50 rev/s: never hit below the limit
  config.motor.vel_limit_revps = 20.0;
  return config;
}

}  // namespace dfcov::sim::test
