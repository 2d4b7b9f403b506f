#pragma once
// A counter of every heap call made by the process while it is armed. Linking
// counting_allocator.cpp into a test replaces malloc, calloc, realloc, free, aligned_alloc,
// posix_memalign, memalign, valloc, pvalloc and every global operator new/delete (plain,
// array, nothrow, sized and aligned variants) with versions that count and forward to glibc's
// allocator (__libc_malloc and friends), so allocations made inside shared libraries
// (libstdc++, CMocka) are seen too.
//
// Under AddressSanitizer the sanitizer owns malloc and operator new; replacing them would
// bypass its checks, so the counter installs ASan's malloc/free hooks instead, which see every
// allocation its allocator serves (malloc family and operator new alike).
//
// CMocka allocates for its own bookkeeping: arm only around the code under test, and do not
// call CMocka's assertions while armed.
#include <cstddef>

namespace dfcov::test::alloc {

void arm();
void disarm();
std::size_t allocations();    // heap acquisitions counted while armed (malloc … new)
std::size_t deallocations();  // non-null releases counted while armed (free, delete)
const char* mechanism();      // how the counting is done in this build

}  // namespace dfcov::test::alloc
