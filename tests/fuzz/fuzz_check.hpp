#pragma once
// A property a fuzz target checks: when it fails, say which one before aborting, so the crash
// report names the broken rule and not only a line of the target.
#include <cstdio>
#include <cstdlib>

namespace dfcov::fuzz {

inline void check(bool holds, const char* property, const char* detail = "") {
  if (holds) return;
  std::fprintf(stderr, "fuzz property violated: %s %s\n", property, detail);
  std::abort();
}

}  // namespace dfcov::fuzz
