#pragma once
// A counter of every heap call made by the process while it is armed. Link it with
// tests/support/heap_interposer.cpp, which sees every malloc-family call and every global
// operator new/delete (inside shared libraries too; under AddressSanitizer through its hooks).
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
