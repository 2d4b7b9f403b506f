#pragma once
// The frames one poll wants on the bus. Fixed capacity so a poll never allocates; a full outbox
// drops the frame and counts it, and the caller sees capacity_exceeded (the drivers keep
// one-shot requests such as Estop pending until a push succeeds).
#include <array>
#include <cstddef>
#include <cstdint>

#include "dfcov/common/can/odrive_can_simple.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/common/status.hpp"

namespace dfcov::drive {

// 4 axes × at most 5 frames per poll (Estop or stop pair, Clear_Errors, mode, set-point, state)
// fit with room to spare.
inline constexpr std::size_t kOutboxCapacity = 32;

class FrameOutbox {
 public:
  static constexpr std::size_t capacity() { return kOutboxCapacity; }

  Status push(const can::Frame& frame);
  // Encodes first; an encoding error is returned and nothing is queued (not counted as a drop).
  Status push(const can::Message& message);

  Span<const can::Frame> frames() const { return Span<const can::Frame>(frames_.data(), size_); }
  const can::Frame* begin() const { return frames_.data(); }
  const can::Frame* end() const { return frames_.data() + size_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == kOutboxCapacity; }

  // Frames refused because the outbox was full, since construction (clear() keeps it).
  std::uint32_t dropped() const { return dropped_; }
  // Called by the sender once the frames are on the bus.
  void clear() { size_ = 0; }

 private:
  std::array<can::Frame, kOutboxCapacity> frames_{};
  std::size_t size_ = 0;
  std::uint32_t dropped_ = 0;
};

}  // namespace dfcov::drive
