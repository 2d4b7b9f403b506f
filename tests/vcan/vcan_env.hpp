#pragma once
// The vcan interfaces scripts/run-with-vcan.sh made for this test program: "<prefix>0", "<prefix>1"...
// A program started any other way fails loudly instead of skipping.
#include <cstdio>
#include <cstdlib>
#include <string>

namespace dfcov::test {

inline std::string vcan_interface(int index) {
  const char* prefix = std::getenv("DFCOV_VCAN_PREFIX");
  if (prefix == nullptr) {
    std::fprintf(stderr, "DFCOV_VCAN_PREFIX is not set: run this test through scripts/run-with-vcan.sh\n");
    std::exit(1);
  }
  return std::string(prefix) + std::to_string(index);
}

}  // namespace dfcov::test
