// See thread_counting_allocator.hpp. Test code only. The heap calls reach this counter through
// tests/support/heap_interposer.cpp.
#include "thread_counting_allocator.hpp"

#include <atomic>
#include <cstddef>

#include "heap_interposer.hpp"

namespace {
// Constant-initialised thread_local in the executable: reading it needs no allocation and no
// call (local-exec TLS), so it is safe inside malloc itself.
thread_local bool t_armed = false;
std::atomic<std::size_t> g_allocations{0};
std::atomic<std::size_t> g_deallocations{0};
// Installed before main(): the other threads' allocations must already pass through hooks
// that look at their own (unarmed) flag.
const bool g_installed = dfcov::test::heap::install();
}  // namespace

namespace dfcov::test::heap {
void note_allocation() {
  if (t_armed) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
void note_deallocation(const volatile void* p) {
  if (t_armed && p != nullptr) g_deallocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace dfcov::test::heap

namespace dfcov::test::thread_alloc {
void arm() {
  g_allocations.store(0);
  g_deallocations.store(0);
  t_armed = true;
}
void disarm() { t_armed = false; }
std::size_t allocations() { return g_allocations.load(); }
std::size_t deallocations() { return g_deallocations.load(); }
const char* mechanism() {
  return g_installed ? dfcov::test::heap::mechanism() : "none (hooks refused)";
}
bool sees_an_allocation() {
  arm();
  auto* volatile p = new int(3);
  delete p;
  disarm();
  return allocations() >= 1;
}
}  // namespace dfcov::test::thread_alloc
