#pragma once
// Errors are values: every fallible call in the restricted code returns a Status.
#include <cstdint>

namespace dfcov {

enum class Status : std::uint8_t {
  ok = 0,
  invalid_argument,   // a parameter outside its documented range
  not_finite,         // NaN or infinity where a number was required
  capacity_exceeded,  // a compile-time capacity would be exceeded
  out_of_range,       // an index or a coordinate outside the map
  not_configured,     // a call made before the object was set up
  unknown_id,         // an agent, node or target id nobody registered
};

// Stable text for logs and test messages; never null.
const char* status_name(Status status);

constexpr bool is_ok(Status status) { return status == Status::ok; }

}  // namespace dfcov
