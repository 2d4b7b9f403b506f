// Fixture of check_symbols_detects_malloc: deliberately breaks the restricted rules by calling
// malloc and free, so the symbol check must reject this library and name malloc and free.
#include <cstddef>
#include <cstdlib>

std::size_t dfcov_fixture_helper(std::size_t n);

void* dfcov_fixture_allocate(std::size_t n) { return std::malloc(dfcov_fixture_helper(n)); }
void dfcov_fixture_release(void* p) { std::free(p); }
