#include "dfcov/can_bus/tx_queue.hpp"

namespace dfcov::can_bus {

namespace {
using can::command_of;
using can::is_set_point;
using can::node_of;
// Endpoint accesses (RxSdo) share one id per node but are different requests: the watchdog's
// timeout write, its enable write and their reads must all arrive, in order. Only a newer access
// of the same kind to the same endpoint (opcode and endpoint id, bytes 0..2) supersedes one.
bool same_intent(const can::Frame& queued, const can::Frame& frame) {
  if (queued.id != frame.id) return false;
  if (command_of(frame) != can::kCommandRxSdo) return true;
  return queued.data[0] == frame.data[0] && queued.data[1] == frame.data[1] && queued.data[2] == frame.data[2];
}
}  // namespace

void TxQueue::push_estop(const can::Frame& frame) {
  // Keep everything but this node's set-points (a set-point after the Estop would be obeyed by
  // a drive that has since been cleared), then put the Estop first.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < size_; ++i) {
    const can::Frame queued = slots_[(head_ + i) % kTxQueueCapacity];
    const bool same_node = node_of(queued) == node_of(frame);
    if ((same_node && is_set_point(queued)) || queued.id == frame.id) {
      ++replaced_;
      continue;
    }
    slots_[(head_ + kept) % kTxQueueCapacity] = queued;
    ++kept;
  }
  size_ = kept;
  if (size_ == kTxQueueCapacity) {
    --size_;  // the newest frame makes room: an Estop is never the one dropped
    ++dropped_;
  }
  head_ = (head_ + kTxQueueCapacity - 1) % kTxQueueCapacity;
  slots_[head_] = frame;
  ++size_;
}

void TxQueue::push(const can::Frame& frame) {
  if (command_of(frame) == static_cast<std::uint8_t>(can::CommandId::estop)) {
    push_estop(frame);
    return;
  }
  for (std::size_t i = 0; i < size_; ++i) {
    can::Frame& queued = slots_[(head_ + i) % kTxQueueCapacity];
    if (same_intent(queued, frame)) {
      queued = frame;
      ++replaced_;
      return;
    }
  }
  if (size_ == kTxQueueCapacity) {
    pop();
    ++dropped_;
  }
  slots_[(head_ + size_) % kTxQueueCapacity] = frame;
  ++size_;
}

void TxQueue::pop() {
  if (size_ == 0) return;
  head_ = (head_ + 1) % kTxQueueCapacity;
  --size_;
}

void TxQueue::clear() {
  head_ = 0;
  size_ = 0;
}

}  // namespace dfcov::can_bus
