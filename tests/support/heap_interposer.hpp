#pragma once
// Sees every heap call of the process, for the allocation-counting tests. Linking
// heap_interposer.cpp replaces malloc, calloc, realloc, free, aligned_alloc, posix_memalign,
// memalign, valloc, pvalloc and every global operator new/delete (plain, array, nothrow, sized
// and aligned) with versions that report to note_allocation/note_deallocation and forward to
// glibc's allocator (__libc_malloc and friends), so calls made inside shared libraries are seen
// too. Under AddressSanitizer the sanitizer owns malloc and operator new (replacing them would
// bypass its checks): install() sets ASan's malloc/free hooks instead, which see the same calls.
//
// A counter (tests/unit/counting_allocator.cpp: the whole process; tests/dds/
// thread_counting_allocator.cpp: one thread) defines the two note functions; they run inside
// malloc, so they must not allocate.
#include <cstddef>

namespace dfcov::test::heap {

void note_allocation();
void note_deallocation(const volatile void* p);  // p may be null (not counted then)

// Makes sure the interposition is active (ASan hooks installed); true when it is.
bool install();
const char* mechanism();

}  // namespace dfcov::test::heap
