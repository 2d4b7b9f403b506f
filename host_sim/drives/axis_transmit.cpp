// What an emulated axis transmits: ODrive's heartbeat, encoder estimates and (if configured)
// Get_Iq / Get_Torques readbacks, or — under DriveFault::corrupt_frames — deliberately
// malformed versions of them.
#include <cstring>
#include <limits>

#include "drives/emulated_axis.hpp"

namespace dfcov::sim {

namespace {

constexpr std::uint8_t kFlagTrajectoryDone = 0x01;  // velocity control has no trajectory: always done
constexpr std::uint8_t kCorruptHeartbeatLength = 5;
constexpr std::uint8_t kTruncatedEncoderLength = 4;
constexpr std::uint8_t kTruncatedReadbackLength = 4;

}  // namespace

void EmulatedAxis::emit_heartbeat(FrameSink& sink, double at_s) {
  if (fault_ == DriveFault::silent) return;
  can::Frame frame;
  if (fault_ == DriveFault::corrupt_frames) {
    frame.id = can::frame_id(config_.node_id, can::CommandId::heartbeat);
    frame.length = kCorruptHeartbeatLength;
    for (std::size_t i = 0; i < frame.data.size(); ++i) {
      frame.data[i] = static_cast<std::uint8_t>(0xA5u ^ (heartbeats_due_ * 37u + i * 11u));
    }
    ++counters_.corrupt_frames_sent;
  } else {
    can::Message m;
    m.node_id = config_.node_id;
    m.command = can::CommandId::heartbeat;
    m.axis_error = axis_error_;
    m.axis_state = static_cast<std::uint8_t>(axis_state_);
    m.procedure_result = 0;
    m.flags = kFlagTrajectoryDone;
    if (!is_ok(can::encode(m, frame))) return;
  }
  sink.send(frame, at_s);
  ++counters_.heartbeats_sent;
}

std::uint32_t EmulatedAxis::flood_id() const {
  return config_.flood_can_id < 0 ? can::frame_id(config_.node_id, can::CommandId::heartbeat)
                                  : static_cast<std::uint32_t>(config_.flood_can_id);
}

void EmulatedAxis::emit_flood(FrameSink& sink, double at_s) {
  can::Message m;
  m.node_id = config_.node_id;
  m.command = can::CommandId::heartbeat;
  m.axis_error = axis_error_;
  m.axis_state = static_cast<std::uint8_t>(axis_state_);
  m.flags = kFlagTrajectoryDone;
  can::Frame frame;
  if (!is_ok(can::encode(m, frame))) return;
  frame.id = flood_id();
  sink.send(frame, at_s);
  ++counters_.flood_frames_sent;
}

void EmulatedAxis::emit_encoder(FrameSink& sink, double at_s) {
  if (fault_ == DriveFault::silent) return;
  can::Message m;
  m.node_id = config_.node_id;
  m.command = can::CommandId::get_encoder_estimates;
  m.position_rev = static_cast<float>(position_rev());
  m.velocity_revps = static_cast<float>(velocity_revps());
  can::Frame frame;
  if (!is_ok(can::encode(m, frame))) return;
  if (fault_ == DriveFault::corrupt_frames) {
    if (encoders_due_ % 2 == 0) {
      frame.length = kTruncatedEncoderLength;
    } else {
      const float nan = std::numeric_limits<float>::quiet_NaN();
      std::uint32_t bits = 0;
      std::memcpy(&bits, &nan, sizeof bits);
      for (std::size_t i = 0; i < 4; ++i) frame.data[4 + i] = static_cast<std::uint8_t>(bits >> (8 * i));
    }
    ++counters_.corrupt_frames_sent;
  }
  sink.send(frame, at_s);
  ++counters_.encoder_frames_sent;
}

void EmulatedAxis::emit_readback(FrameSink& sink, double at_s, can::CommandId command) {
  if (fault_ == DriveFault::silent) return;
  can::Message m;
  m.node_id = config_.node_id;
  m.command = command;
  const double applied_nm = applied_torque_nm();
  // The target is what the controller asks: the torque input in torque control, the velocity
  // loop's own output otherwise (its current loop is ideal, so target and estimate agree).
  const double target_nm = torque_controlled() ? torque_motor_.target_torque_nm() : applied_nm;
  const double kt = torque_motor_.params().torque_constant_nm_per_a;
  if (command == can::CommandId::get_iq) {
    m.iq_setpoint_a = static_cast<float>(target_nm / kt);
    m.iq_measured_a = static_cast<float>(applied_nm / kt);
  } else {
    m.torque_target_nm = static_cast<float>(target_nm);
    m.torque_estimate_nm = static_cast<float>(applied_nm);
  }
  can::Frame frame;
  if (!is_ok(can::encode(m, frame))) return;
  if (fault_ == DriveFault::corrupt_frames) {
    frame.length = kTruncatedReadbackLength;
    ++counters_.corrupt_frames_sent;
  }
  sink.send(frame, at_s);
  ++counters_.readback_frames_sent;
}

}  // namespace dfcov::sim
