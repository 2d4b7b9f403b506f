#include "dfcov/can_bus/tx_queue.hpp"

namespace dfcov::can_bus {

void TxQueue::push(const can::Frame& frame) {
  for (std::size_t i = 0; i < size_; ++i) {
    can::Frame& queued = slots_[(head_ + i) % kTxQueueCapacity];
    if (queued.id == frame.id) {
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
