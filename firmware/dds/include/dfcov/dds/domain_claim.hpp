#pragma once
// A DDS domain of its own for one run or one test process: two dfsim runs on one machine (two
// users, or tests that ctest runs in parallel) must not meet on a domain, where each would take
// the other's agents for its own. The claim is an flock on <lock_prefix><N>.lock, held until the
// DomainClaim is destroyed (or the process ends).
#include <cstdint>
#include <string>

namespace dfcov::dds {

class DomainClaim {
 public:
  // The first of domains [first, first + count) that no other process holds, tried from
  // first + (start mod count) on; the one at that place, unclaimed, when every lock is taken or
  // none can be made.
  DomainClaim(const std::string& lock_prefix, std::uint32_t first, std::uint32_t count, std::uint32_t start);
  ~DomainClaim();
  DomainClaim(const DomainClaim&) = delete;
  DomainClaim& operator=(const DomainClaim&) = delete;

  std::uint32_t domain() const { return domain_; }
  bool held() const { return fd_ >= 0; }

 private:
  std::uint32_t domain_ = 0;
  int fd_ = -1;
};

}  // namespace dfcov::dds
