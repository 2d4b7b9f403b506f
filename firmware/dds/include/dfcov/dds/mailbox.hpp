#pragma once
// A fixed-capacity FIFO between the control-loop thread and the DDS I/O thread. Full: the
// oldest item is dropped to make room (the newest state matters most), and the caller counts
// it. With capacity 1 it is a latest-value-wins slot.
//
// Locking: a priority-inheriting mutex (pi_mutex.hpp) held for one copy of one item (≤ ~1 KiB)
// and nothing else; neither side waits on a condition. Its uncontended path is one atomic operation and never enters the
// kernel; contended, the loop waits at most for the other side's single copy. No allocation:
// the storage is a member array.
#include <array>
#include <cstddef>
#include <mutex>

#include "dfcov/dds/pi_mutex.hpp"

namespace dfcov::dds {

template <typename T, std::size_t N>
class Mailbox {
  static_assert(N > 0, "a mailbox holds at least one item");

 public:
  static constexpr std::size_t kCapacity = N;

  // Appends a copy; true when the oldest item had to be dropped for it.
  bool push(const T& item) {
    std::lock_guard<PiMutex> lock(mutex_);
    bool dropped = false;
    if (count_ == N) {
      oldest_ = (oldest_ + 1) % N;
      --count_;
      dropped = true;
    }
    slots_[(oldest_ + count_) % N] = item;
    ++count_;
    return dropped;
  }

  // Moves the oldest item out; false when empty.
  bool pop(T& out) {
    std::lock_guard<PiMutex> lock(mutex_);
    if (count_ == 0) return false;
    out = slots_[oldest_];
    oldest_ = (oldest_ + 1) % N;
    --count_;
    return true;
  }

  std::size_t size() const {
    std::lock_guard<PiMutex> lock(mutex_);
    return count_;
  }
  bool lock_inherits_priority() const { return mutex_.inherits_priority(); }

 private:
  mutable PiMutex mutex_;
  std::array<T, N> slots_{};
  std::size_t oldest_ = 0;
  std::size_t count_ = 0;
};

}  // namespace dfcov::dds
