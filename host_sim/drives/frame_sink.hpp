#pragma once
// Where an emulated drive puts the frames it transmits. The drive knows nothing of sockets:
// the bus process gives it a sink (its own socket writer, or a FrameBuffer) and sends on.
// Every frame carries the simulated time at which the drive emitted it, so a caller that
// advances in coarse steps can still replay the bus in time order.
#include <array>
#include <cstddef>
#include <cstdint>

#include "dfcov/common/can/odrive_can_simple.hpp"

namespace dfcov::sim {

struct TimedFrame {
  can::Frame frame{};
  double at_s = 0.0;
};

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void send(const can::Frame& frame, double at_s) = 0;
};

// A fixed-capacity sink: never allocates; frames beyond the capacity are counted and lost,
// as a full transmit queue would lose them.
template <std::size_t Capacity>
class FrameBuffer final : public FrameSink {
 public:
  void send(const can::Frame& frame, double at_s) override {
    if (size_ == Capacity) {
      ++dropped_;
      return;
    }
    frames_[size_++] = TimedFrame{frame, at_s};
  }
  void clear() { size_ = 0; }

  std::size_t size() const { return size_; }
  const TimedFrame& operator[](std::size_t i) const { return frames_[i]; }
  const TimedFrame* begin() const { return frames_.data(); }
  const TimedFrame* end() const { return frames_.data() + size_; }
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::array<TimedFrame, Capacity> frames_{};
  std::size_t size_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace dfcov::sim
