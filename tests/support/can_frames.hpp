#pragma once
// CAN Simple frames for tests and benchmarks, built through the real codec (common/can), so a
// test never carries hand-made bytes that could drift from it. A message the codec refuses is a
// bug in the test itself: it aborts with the reason.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "dfcov/common/can/odrive_can_simple.hpp"

namespace dfcov::test {

inline can::Frame frame_of(const can::Message& m) {
  can::Frame frame;
  const Status s = can::encode(m, frame);
  if (!is_ok(s)) {
    std::fprintf(stderr, "can_frames: the codec refused command %u for node %u: %s\n",
                 static_cast<unsigned>(m.command), static_cast<unsigned>(m.node_id), status_name(s));
    std::abort();
  }
  return frame;
}

inline can::Message command_message(std::uint8_t node, can::CommandId command) {
  can::Message m;
  m.node_id = node;
  m.command = command;
  return m;
}

inline can::Frame bare_command(std::uint8_t node, can::CommandId command) {
  return frame_of(command_message(node, command));
}

inline can::Frame set_axis_state(std::uint8_t node, std::uint32_t state) {
  can::Message m = command_message(node, can::CommandId::set_axis_state);
  m.requested_state = state;
  return frame_of(m);
}

inline can::Frame set_controller_mode(std::uint8_t node, std::uint32_t control, std::uint32_t input) {
  can::Message m = command_message(node, can::CommandId::set_controller_mode);
  m.control_mode = control;
  m.input_mode = input;
  return frame_of(m);
}

inline can::Frame set_input_vel(std::uint8_t node, float velocity_revps) {
  can::Message m = command_message(node, can::CommandId::set_input_vel);
  m.input_velocity_revps = velocity_revps;
  return frame_of(m);
}

// What a drive sends.
inline can::Frame heartbeat(std::uint8_t node, std::uint8_t axis_state, std::uint32_t axis_error = 0,
                            std::uint8_t flags = 0) {
  can::Message m = command_message(node, can::CommandId::heartbeat);
  m.axis_state = axis_state;
  m.axis_error = axis_error;
  m.flags = flags;
  return frame_of(m);
}

inline can::Frame encoder_estimates(std::uint8_t node, float position_rev, float velocity_revps) {
  can::Message m = command_message(node, can::CommandId::get_encoder_estimates);
  m.position_rev = position_rev;
  m.velocity_revps = velocity_revps;
  return frame_of(m);
}

}  // namespace dfcov::test
