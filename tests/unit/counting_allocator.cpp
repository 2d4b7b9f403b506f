// See counting_allocator.hpp. Test code only: never linked into the controller. The heap calls
// reach this counter through tests/support/heap_interposer.cpp.
#include "counting_allocator.hpp"

#include <cstddef>

#include "heap_interposer.hpp"

namespace {
// Single-threaded tests: plain counters. volatile keeps the compiler from caching `armed`
// across the calls it cannot see into.
volatile bool g_armed = false;
volatile std::size_t g_allocations = 0;
volatile std::size_t g_deallocations = 0;
}  // namespace

namespace dfcov::test::heap {
void note_allocation() {
  if (g_armed) g_allocations = g_allocations + 1;
}
void note_deallocation(const volatile void* p) {
  if (g_armed && p != nullptr) g_deallocations = g_deallocations + 1;
}
}  // namespace dfcov::test::heap

namespace dfcov::test::alloc {
void arm() {
  (void)heap::install();
  g_allocations = 0;
  g_deallocations = 0;
  g_armed = true;
}
void disarm() { g_armed = false; }
std::size_t allocations() { return g_allocations; }
std::size_t deallocations() { return g_deallocations; }
const char* mechanism() { return heap::mechanism(); }
}  // namespace dfcov::test::alloc
