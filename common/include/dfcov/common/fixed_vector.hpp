#pragma once
// A vector whose capacity is fixed at compile time: storage lives inside the object, so it
// never allocates. push_back reports a full vector instead of growing.
#include <array>
#include <cstddef>

#include "dfcov/common/span.hpp"
#include "dfcov/common/status.hpp"

namespace dfcov {

template <typename T, std::size_t Capacity>
class FixedVector {
  static_assert(Capacity > 0, "a FixedVector needs room for at least one element");

 public:
  static constexpr std::size_t capacity() { return Capacity; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == Capacity; }

  Status push_back(const T& value) {
    if (size_ == Capacity) return Status::capacity_exceeded;
    items_[size_++] = value;
    return Status::ok;
  }
  void pop_back() {
    if (size_ > 0) --size_;
  }
  void clear() { size_ = 0; }
  // Removes element i by moving the last one into its place (order is not kept).
  void swap_remove(std::size_t i) {
    if (i >= size_) return;
    items_[i] = items_[size_ - 1];
    --size_;
  }

  T& operator[](std::size_t i) { return items_[i]; }
  const T& operator[](std::size_t i) const { return items_[i]; }
  T* begin() { return items_.data(); }
  T* end() { return items_.data() + size_; }
  const T* begin() const { return items_.data(); }
  const T* end() const { return items_.data() + size_; }

  Span<const T> view() const { return Span<const T>(items_.data(), size_); }

 private:
  std::array<T, Capacity> items_{};
  std::size_t size_ = 0;
};

}  // namespace dfcov
