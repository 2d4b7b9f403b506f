#include "dfcov/drive/frame_outbox.hpp"

namespace dfcov::drive {


Status FrameOutbox::push(const can::Frame& frame) {
  if (size_ == kOutboxCapacity) {
    ++dropped_;
    return Status::capacity_exceeded;
  }
  frames_[size_++] = frame;
  return Status::ok;
}

Status FrameOutbox::push(const can::Message& message) {
  can::Frame frame;
  const Status encoded = can::encode(message, frame);
  if (!is_ok(encoded)) return encoded;
  return push(frame);
}

Status FrameOutbox::push_urgent(const can::Frame& frame) {
  // The ordinary set-points of this node are obsolete: remove them, keeping the rest in order.
  std::size_t kept = urgent_;
  for (std::size_t i = urgent_; i < size_; ++i) {
    if (can::is_set_point(frames_[i]) && can::node_of(frames_[i]) == can::node_of(frame)) {
      ++superseded_;
      continue;
    }
    frames_[kept++] = frames_[i];
  }
  size_ = kept;
  if (size_ == kOutboxCapacity) {
    // Make room by displacing the newest ordinary set-point.
    std::size_t victim = size_;
    for (std::size_t i = size_; i > urgent_; --i) {
      if (can::is_set_point(frames_[i - 1])) {
        victim = i - 1;
        break;
      }
    }
    ++dropped_;
    if (victim == size_) return Status::capacity_exceeded;
    for (std::size_t i = victim; i + 1 < size_; ++i) frames_[i] = frames_[i + 1];
    --size_;
  }
  for (std::size_t i = size_; i > urgent_; --i) frames_[i] = frames_[i - 1];
  frames_[urgent_] = frame;
  ++urgent_;
  ++size_;
  return Status::ok;
}

Status FrameOutbox::push_urgent(const can::Message& message) {
  can::Frame frame;
  const Status encoded = can::encode(message, frame);
  if (!is_ok(encoded)) return encoded;
  return push_urgent(frame);
}

}  // namespace dfcov::drive
