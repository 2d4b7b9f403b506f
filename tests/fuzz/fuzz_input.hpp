#pragma once
// Reads typed values off a fuzzer's byte string, front to back. Past the end every read gives
// zero bytes, so a target never needs to check the length itself and every prefix of an
// interesting input is still a valid input (libFuzzer's shrinking relies on that).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

namespace dfcov::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool empty() const { return offset_ >= size_; }
  std::size_t remaining() const { return empty() ? 0 : size_ - offset_; }

  // Any trivially copyable value, including IDL structs: fixed-size members only
  // (idl/dfcov.idl), so every bit pattern is a sample a hostile participant could send.
  template <typename T>
  T take() {
    static_assert(std::is_trivially_copyable_v<T>, "only plain bytes can be taken");
    T value;
    std::memset(&value, 0, sizeof value);
    const std::size_t n = remaining() < sizeof value ? remaining() : sizeof value;
    if (n > 0) std::memcpy(&value, data_ + offset_, n);
    offset_ += sizeof value;
    return value;
  }

  // A double anywhere on the line, NaN and infinities included.
  double take_double() { return take<double>(); }

  // The rest of the input as text.
  std::string rest_as_text() {
    const std::size_t n = remaining();
    std::string text(reinterpret_cast<const char*>(data_ + offset_), n);
    offset_ = size_;
    return text;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
};

}  // namespace dfcov::fuzz
