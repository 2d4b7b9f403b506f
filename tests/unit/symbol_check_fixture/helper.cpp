// Fixture of check_symbols_detects_malloc: a symbol defined in one object of the library and
// used by another, which the check must accept.
#include <cstddef>

std::size_t dfcov_fixture_helper(std::size_t n) { return 2 * n + 1; }
