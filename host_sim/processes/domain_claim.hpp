#pragma once
// A DDS domain of its own for one process-mode run: two dfsim runs on one machine (two users,
// or tests that ctest runs in parallel) must not meet on a domain, where each would take the
// other's agents for its own. The claim is an flock on /tmp/dfcov-domain-N.lock, held until the
// DomainClaim is destroyed (or the process ends).
#include <cstdint>

namespace dfcov::sim {

class DomainClaim {
 public:
  // The first of domains [first, first + count) that no other process holds, tried from
  // first + (start mod count) on; the one at that place, unclaimed, when every lock is taken or
  // none can be made.
  DomainClaim(std::uint32_t first, std::uint32_t count, std::uint32_t start);
  ~DomainClaim();
  DomainClaim(const DomainClaim&) = delete;
  DomainClaim& operator=(const DomainClaim&) = delete;

  std::uint32_t domain() const { return domain_; }
  bool held() const { return fd_ >= 0; }

 private:
  std::uint32_t domain_ = 0;
  int fd_ = -1;
};

}  // namespace dfcov::sim
