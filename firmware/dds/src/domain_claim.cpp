#include "dfcov/dds/domain_claim.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace dfcov::dds {

DomainClaim::DomainClaim(const std::string& lock_prefix, std::uint32_t first, std::uint32_t count,
                         std::uint32_t start) {
  const std::uint32_t from = count == 0 ? 0 : start % count;
  domain_ = first + from;
  for (std::uint32_t k = 0; k < count; ++k) {
    const std::uint32_t domain = first + (from + k) % count;
    const std::string path = lock_prefix + std::to_string(domain) + ".lock";
    const int fd = open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
      domain_ = domain;
      fd_ = fd;
      return;
    }
    close(fd);
  }
}

DomainClaim::~DomainClaim() {
  if (fd_ >= 0) close(fd_);
}

}  // namespace dfcov::dds
