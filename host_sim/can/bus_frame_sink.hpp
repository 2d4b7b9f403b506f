#pragma once
// Emulated drives transmitting onto a real SocketCAN bus: the FrameSink a DriveBank writes
// into, sending each frame at once (the bank emits them in time order).
#include "dfcov/can_bus/socketcan_bus.hpp"
#include "drives/frame_sink.hpp"

namespace dfcov::sim {

class BusFrameSink final : public FrameSink {
 public:
  explicit BusFrameSink(can_bus::SocketCanBus& bus) : bus_(bus) {}
  void send(const can::Frame& frame, double /*at_s*/) override {
    if (!is_ok(bus_.send(frame))) ++send_failures_;
  }
  std::uint64_t send_failures() const { return send_failures_; }

 private:
  can_bus::SocketCanBus& bus_;
  std::uint64_t send_failures_ = 0;
};

}  // namespace dfcov::sim
