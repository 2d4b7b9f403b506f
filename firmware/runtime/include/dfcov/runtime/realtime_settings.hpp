#pragma once
// What a robot asks of its memory and its control thread (realtime_setup.hpp applies it).
// Plain values only, so the agent's restricted settings can hold them.
#include <cstddef>
#include <cstdint>

namespace dfcov::runtime {

enum class MemoryLock : std::uint8_t {
  off = 0,      // leave memory pageable (a development machine)
  try_lock = 1, // lock if allowed, say so if not, and run anyway
  require = 2,  // refuse to run unless locked
};

struct RealtimeSettings {
  MemoryLock memory_lock = MemoryLock::off;
  std::int32_t priority = 0;  // 0: the normal scheduler; 1..99: SCHED_FIFO at that priority
  std::int32_t cpu = -1;      // -1: any CPU; else the loop thread runs on this one only
};

inline constexpr std::int32_t kMaxFifoPriority = 99;
// Stack the loop may use, touched once so its pages are present (and locked) before it runs.
inline constexpr std::size_t kPrefaultStack_bytes = 256 * 1024;

}  // namespace dfcov::runtime
