#pragma once
// Frames the kernel could not take yet (ENOBUFS/EAGAIN). Bounded, and keyed by CAN id: a newer
// frame with the same id replaces the queued one in place, so after a burst each axis gets its
// newest set-point, in the order the axes were first queued, and never a stale one. Endpoint
// accesses (RxSdo) are keyed by id, opcode and endpoint, so a bring-up's four watchdog frames
// all stay. An Estop never waits: it goes to the front and takes that node's queued set-points
// with it.
#include <array>
#include <cstddef>
#include <cstdint>

#include "dfcov/common/can/odrive_can_simple.hpp"

namespace dfcov::can_bus {

inline constexpr std::size_t kTxQueueCapacity = 64;

class TxQueue {
 public:
  // Queues or replaces. When full of other ids the oldest frame is dropped (and counted): the
  // newest intent is the one that matters to a drive. An Estop goes first (push_estop).
  void push(const can::Frame& frame);
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  const can::Frame& front() const { return slots_[head_]; }
  void pop();
  void clear();

  std::uint32_t replaced() const { return replaced_; }
  std::uint32_t dropped() const { return dropped_; }

 private:
  void push_estop(const can::Frame& frame);

  std::array<can::Frame, kTxQueueCapacity> slots_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::uint32_t replaced_ = 0;
  std::uint32_t dropped_ = 0;
};

}  // namespace dfcov::can_bus
