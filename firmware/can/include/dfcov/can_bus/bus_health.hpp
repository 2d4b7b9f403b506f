#pragma once
// What the CAN controller says about the bus, from SocketCAN error frames
// (linux/can/error.h). Pure: the socket layer hands each error frame's id and data here.
#include <array>
#include <cstdint>

namespace dfcov::can_bus {

// Worst first: a firmware that sees bus_off must stop trusting every drive on the bus.
enum class BusState : std::uint8_t {
  error_active = 0,   // normal operation
  error_warning = 1,  // error counters above 96: still working, worth logging
  error_passive = 2,  // counters above 127: frames may be delayed, set-points can go stale
  bus_off = 3,        // the controller has left the bus: nothing is sent or received
};

const char* bus_state_name(BusState state);

struct BusErrorCounters {
  std::uint32_t error_frames = 0;
  std::uint32_t bus_off_events = 0;
  std::uint32_t restarts = 0;
  std::uint32_t controller_problems = 0;  // warning / passive / overflow reports
  std::uint32_t rx_overflows = 0;         // the controller lost received frames
  std::uint32_t tx_timeouts = 0;
  std::uint32_t protocol_violations = 0;
  std::uint32_t no_acks = 0;              // nobody acknowledged our frame: drives unplugged?
};

class BusHealth {
 public:
  // `error_class` is the can_id of an error frame without CAN_ERR_FLAG; `data` its payload.
  void on_error_frame(std::uint32_t error_class, const std::array<std::uint8_t, 8>& data);

  BusState state() const { return state_; }
  bool can_transmit() const { return state_ != BusState::bus_off; }
  // True once after every bus-off → restart transition: the owner re-runs drive bring-up.
  bool take_restart_event();
  const BusErrorCounters& counters() const { return counters_; }

 private:
  BusState state_ = BusState::error_active;
  bool restart_pending_ = false;
  BusErrorCounters counters_{};
};

}  // namespace dfcov::can_bus
