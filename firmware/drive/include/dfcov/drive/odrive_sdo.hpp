#pragma once
// ODrive 0.6 CAN Simple endpoint access (RxSdo 0x004 robot → drive, TxSdo 0x005 drive → robot),
// the part of the protocol the firmware needs to configure and read back the drive's own
// watchdog. Kept beside the driver rather than in the common codec because that codec treats
// every command outside its fixed subset as an error, and these frames carry an endpoint id
// whose meaning depends on the drive's firmware release.
//
// Payload (8 bytes, little-endian): RxSdo = opcode (0 read, 1 write), endpoint id (u16),
// reserved (u8), value (4 bytes); TxSdo (the answer to a read) = reserved (u8), endpoint id
// (u16), reserved (u8), value. A value narrower than 4 bytes (bool: 1) sits in the low bytes.
#include <cstdint>

#include "dfcov/common/can/odrive_can_simple.hpp"
#include "dfcov/common/status.hpp"

namespace dfcov::drive {

inline constexpr std::uint8_t kSdoPayloadLength = 8;

// Endpoint ids of axis0.config.watchdog_timeout (float, s) and axis0.config.enable_watchdog
// (bool) in the flat_endpoints.json of an ODrive 0.6 release (ODrive S1 / Pro). Endpoint ids
// move between firmware releases, so they are AxisConfig values with these as defaults; check
// them against the flat_endpoints.json of the firmware on the drives.
inline constexpr std::uint16_t kEndpointWatchdogTimeout = 200;
inline constexpr std::uint16_t kEndpointEnableWatchdog = 201;

enum class SdoOpcode : std::uint8_t { read = 0, write = 1 };

struct SdoMessage {
  std::uint8_t node_id = 0;
  bool reply = false;  // false: RxSdo (a request to the drive); true: TxSdo (its answer)
  SdoOpcode opcode = SdoOpcode::read;  // RxSdo only
  std::uint16_t endpoint_id = 0;
  std::uint32_t value = 0;  // the 4 value bytes as a little-endian u32
};

// A standard-id frame whose command is RxSdo or TxSdo (its length not checked).
bool is_sdo_frame(const can::Frame& frame);

// out_of_range: node above 63 or not a standard id; invalid_argument: not an SDO command, a
// length other than 8 or an unknown opcode.
Status encode_sdo(const SdoMessage& message, can::Frame& frame);
Status decode_sdo(const can::Frame& frame, SdoMessage& message);

// A float32 value as the 4 value bytes carry it, and back.
std::uint32_t sdo_value_of(float value);
float sdo_float_of(std::uint32_t value);

}  // namespace dfcov::drive
