#pragma once
// The robot base on its CAN bus: one service() per control period moves everything that has
// arrived into the base, applies the base's timeouts and sends its frames, without blocking.
// Bus faults are acted on here: a bus-off controller takes nothing (the drives' watchdogs stop
// the wheels), and after the controller restarts every axis is cleared and brought up again.
#include <cstddef>
#include <cstdint>

#include "dfcov/can_bus/socketcan_bus.hpp"
#include "dfcov/drive/frame_outbox.hpp"
#include "dfcov/drive/robot_base.hpp"

namespace dfcov::can_bus {

// Bounds one service(): at 4 axes × 110 frames/s a 10 ms period brings about 5 frames, so
// this only matters when something floods the bus, and then the loop still keeps its period
// (a few microseconds a frame on a board). What a service leaves waits in the socket; once its
// receive buffer is full the kernel drops frames, counted in
// bus().counters().frames_dropped_by_kernel.
inline constexpr std::size_t kMaxFramesPerService = 256;

struct DriveBusCounters {
  std::uint32_t services = 0;
  std::uint32_t frames_routed = 0;
  std::uint32_t frames_refused = 0;  // malformed or of a node the base does not own
  std::uint32_t receive_limit_hits = 0;  // services that stopped at kMaxFramesPerService
  std::uint32_t bus_restarts = 0;
  std::uint32_t send_failures = 0;  // the bus refused a frame (bus-off, bad frame)
};

class DriveBusLink {
 public:
  // Opens the bus with kernel filters for the base's own nodes. The base must be configured.
  Status open(const char* interface_name, drive::RobotBase& base);

  // One control period's CAN work at monotonic time now_s: receive(), then transmit().
  Status service(double now_s);
  // Everything that has arrived into the base (bounded by kMaxFramesPerService), bus
  // restarts acted on. A control loop calls this before its tick...
  void receive(double now_s);
  // ... and this after commanding the base: timeouts applied, frames sent.
  Status transmit(double now_s);

  // true (default): a frame's time is now_s minus its kernel-stamped age. false: now_s itself,
  // for a simulated clock (lockstep), where wall-clock ages mean nothing.
  void use_receive_age(bool use) {
    use_receive_age_ = use;
    bus_.measure_ages(use);
  }

  bool is_open() const { return bus_.is_open(); }
  const SocketCanBus& bus() const { return bus_; }
  const DriveBusCounters& counters() const { return counters_; }

 private:
  SocketCanBus bus_{};
  drive::RobotBase* base_ = nullptr;
  drive::FrameOutbox outbox_{};
  DriveBusCounters counters_{};
  bool use_receive_age_ = true;
};

}  // namespace dfcov::can_bus
