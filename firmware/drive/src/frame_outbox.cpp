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

}  // namespace dfcov::drive
