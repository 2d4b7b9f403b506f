#pragma once
// Emulated drives transmitting onto a real SocketCAN bus: the FrameSink a DriveBank writes
// into, sending each frame at once (the bank emits them in time order) or, batched, holding a
// step's frames until release() hands them to the kernel together.
#include <vector>

#include "dfcov/can_bus/socketcan_bus.hpp"
#include "drives/frame_sink.hpp"

namespace dfcov::sim {

class BusFrameSink final : public FrameSink {
 public:
  // Batched: for a caller that advances the drives a whole step at a time (the lockstep
  // world), where the frames' wall-clock spacing within the step means nothing, and one
  // sendmmsg instead of a write per frame matters under user-mode Linux.
  explicit BusFrameSink(can_bus::SocketCanBus& bus, bool batched = false) : bus_(bus), batched_(batched) {}
  void send(const can::Frame& frame, double /*at_s*/) override {
    if (batched_) {
      held_.push_back(frame);
      return;
    }
    if (!is_ok(bus_.send(frame))) ++send_failures_;
  }
  // Batched: sends what is held, in order.
  void release() {
    send_failures_ += bus_.send_all(Span<const can::Frame>(held_.data(), held_.size()));
    held_.clear();
  }
  std::uint64_t send_failures() const { return send_failures_; }

 private:
  can_bus::SocketCanBus& bus_;
  bool batched_ = false;
  std::vector<can::Frame> held_;
  std::uint64_t send_failures_ = 0;
};

}  // namespace dfcov::sim
