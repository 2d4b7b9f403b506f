#pragma once
// Children of the monitor tests, listed so a teardown can kill them: CMocka leaves a failed
// test by longjmp, past the destructors of the handles that would otherwise do it.
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <vector>

namespace dfcov::test {

// pid > 0: one process; the leader of a process group is listed as -pid (the whole group dies).
inline std::vector<pid_t>& test_children() {
  static std::vector<pid_t> pids;
  return pids;
}

inline void forget_test_child(pid_t entry) {
  std::vector<pid_t>& pids = test_children();
  pids.erase(std::remove(pids.begin(), pids.end(), entry), pids.end());
}

inline int kill_test_children(void** = nullptr) {
  for (const pid_t entry : test_children()) {
    kill(entry, SIGKILL);
    waitpid(entry < 0 ? -entry : entry, nullptr, 0);
  }
  test_children().clear();
  return 0;
}

}  // namespace dfcov::test
