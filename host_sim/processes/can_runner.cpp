#include "processes/can_runner.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

namespace dfcov::sim {

namespace {
// Set before the re-exec: a runner that comes back without interfaces must not loop.
constexpr const char* kReexecGuard = "DFCOV_SIM_VCAN_REEXEC";
}  // namespace

std::string vcan_prefix_from_environment() {
  const char* prefix = std::getenv("DFCOV_VCAN_PREFIX");
  return prefix != nullptr ? std::string(prefix) : std::string();
}

bool kernel_has_can() {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) return errno != EAFNOSUPPORT;
  close(fd);
  return true;
}

std::string reexec_under_vcan_runner(const std::string& runner_script, int interfaces,
                                     const std::vector<std::string>& args) {
  if (std::getenv(kReexecGuard) != nullptr) {
    return "the vcan runner gave no interfaces (DFCOV_VCAN_PREFIX unset after " + runner_script + ")";
  }
  if (access(runner_script.c_str(), R_OK) != 0) return "cannot read " + runner_script;
  char self[4096] = {};
  const ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (n <= 0) return "cannot read /proc/self/exe";
  setenv(kReexecGuard, "1", 1);
  setenv("DFCOV_VCAN_COUNT", std::to_string(interfaces).c_str(), 1);
  std::vector<std::string> all{"bash", runner_script, std::string(self, static_cast<std::size_t>(n))};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  execvp("bash", argv.data());
  return std::string("cannot run bash: ") + std::strerror(errno);
}

}  // namespace dfcov::sim
