#pragma once
// A heap counter for one thread: like tests/unit/counting_allocator.hpp, but the armed flag is
// thread_local, so only allocations made by the thread that armed it are counted while
// Cyclone's and the DDS link's own threads allocate freely. Linking
// thread_counting_allocator.cpp replaces the malloc family and every global operator
// new/delete (under AddressSanitizer: its malloc/free hooks instead).
#include <cstddef>

namespace dfcov::test::thread_alloc {

void arm();     // starts counting on the calling thread (and resets the counts)
void disarm();  // stops counting on the calling thread
std::size_t allocations();
std::size_t deallocations();
const char* mechanism();
// One armed new/delete on this thread is counted: the counter is live (else a count of zero
// proves nothing). Leaves the counter disarmed.
bool sees_an_allocation();

}  // namespace dfcov::test::thread_alloc
