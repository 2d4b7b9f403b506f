#include "dfcov/drive/odrive_sdo.hpp"

#include <cstring>

namespace dfcov::drive {

namespace {

constexpr std::uint32_t kMaxStandardId = 0x7FF;

}  // namespace

bool is_sdo_frame(const can::Frame& frame) {
  if (frame.id > kMaxStandardId) return false;
  return can::command_of(frame) == can::kCommandRxSdo || can::command_of(frame) == can::kCommandTxSdo;
}

Status encode_sdo(const SdoMessage& m, can::Frame& frame) {
  if (m.node_id > can::kMaxNodeId) return Status::out_of_range;
  if (!m.reply && m.opcode != SdoOpcode::read && m.opcode != SdoOpcode::write) return Status::invalid_argument;
  frame = can::Frame{};
  frame.id = can::frame_id(m.node_id, m.reply ? can::kCommandTxSdo : can::kCommandRxSdo);
  frame.length = kSdoPayloadLength;
  frame.data[0] = m.reply ? 0 : static_cast<std::uint8_t>(m.opcode);
  frame.data[1] = static_cast<std::uint8_t>(m.endpoint_id & 0xFF);
  frame.data[2] = static_cast<std::uint8_t>(m.endpoint_id >> 8);
  for (std::size_t i = 0; i < 4; ++i) frame.data[4 + i] = static_cast<std::uint8_t>(m.value >> (8 * i));
  return Status::ok;
}

Status decode_sdo(const can::Frame& frame, SdoMessage& m) {
  if (frame.id > kMaxStandardId) return Status::out_of_range;
  if (!is_sdo_frame(frame) || frame.length != kSdoPayloadLength) return Status::invalid_argument;
  SdoMessage out;
  out.node_id = static_cast<std::uint8_t>(can::node_of(frame));
  out.reply = can::command_of(frame) == can::kCommandTxSdo;
  if (!out.reply) {
    if (frame.data[0] > static_cast<std::uint8_t>(SdoOpcode::write)) return Status::invalid_argument;
    out.opcode = static_cast<SdoOpcode>(frame.data[0]);
  }
  out.endpoint_id = static_cast<std::uint16_t>(frame.data[1] | (frame.data[2] << 8));
  for (std::size_t i = 0; i < 4; ++i) out.value |= static_cast<std::uint32_t>(frame.data[4 + i]) << (8 * i);
  m = out;
  return Status::ok;
}

std::uint32_t sdo_value_of(float value) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

float sdo_float_of(std::uint32_t value) {
  float out = 0.0f;
  std::memcpy(&out, &value, sizeof out);
  return out;
}

}  // namespace dfcov::drive
