#pragma once
// The frames one poll wants on the bus. Fixed capacity so a poll never allocates; a full outbox
// drops the frame and counts it, and the caller sees capacity_exceeded (the drivers keep
// one-shot requests such as Estop pending until a push succeeds).
//
// Two classes of frames: ordinary ones (push: bring-up requests, set-points) keep their order;
// urgent ones (push_urgent: Estop and the stop sequence) go out before every ordinary frame, in
// the order they were pushed, and replace what they make obsolete:
//   - an urgent frame removes every ordinary set-point (Set_Input_Vel, Set_Input_Torque) of
//     its node still in the outbox: a set-point queued before an Estop or a stop must not
//     reach the drive, not even ahead of it;
//   - in a full outbox an urgent frame displaces the newest ordinary set-point (of any node:
//     the next poll sends a fresh one); only an outbox with no set-point left refuses it.
#include <array>
#include <cstddef>
#include <cstdint>

#include "dfcov/common/can/odrive_can_simple.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/common/status.hpp"

namespace dfcov::drive {

// 4 axes × at most 6 frames per poll (a restart's first poll: Clear_Errors, the four watchdog
// endpoint accesses and a zero set-point) fit with room to spare.
inline constexpr std::size_t kOutboxCapacity = 32;

class FrameOutbox {
 public:
  static constexpr std::size_t capacity() { return kOutboxCapacity; }

  Status push(const can::Frame& frame);
  // Encodes first; an encoding error is returned and nothing is queued (not counted as a drop).
  Status push(const can::Message& message);
  // Ahead of every ordinary frame (see above). capacity_exceeded (counted as a drop) only when
  // the outbox is full and holds no ordinary set-point to displace.
  Status push_urgent(const can::Frame& frame);
  Status push_urgent(const can::Message& message);

  Span<const can::Frame> frames() const { return Span<const can::Frame>(frames_.data(), size_); }
  const can::Frame* begin() const { return frames_.data(); }
  const can::Frame* end() const { return frames_.data() + size_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == kOutboxCapacity; }
  // How many frames at the front are urgent.
  std::size_t urgent_count() const { return urgent_; }

  // Frames refused because the outbox was full, and set-points displaced by urgent frames in a
  // full outbox, since construction (clear() keeps it).
  std::uint32_t dropped() const { return dropped_; }
  // Set-points removed because an urgent frame of their node made them obsolete.
  std::uint32_t superseded() const { return superseded_; }
  // Called by the sender once the frames are on the bus.
  void clear() {
    size_ = 0;
    urgent_ = 0;
  }

 private:
  std::array<can::Frame, kOutboxCapacity> frames_{};
  std::size_t size_ = 0;
  std::size_t urgent_ = 0;  // frames_[0, urgent_) are urgent
  std::uint32_t dropped_ = 0;
  std::uint32_t superseded_ = 0;
};

}  // namespace dfcov::drive
