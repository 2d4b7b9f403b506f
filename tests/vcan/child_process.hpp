#pragma once
// Child processes for the vcan tests: started with posix_spawn, output to a file, killed and
// reaped for sure when the handle goes (a failed assertion must not leave drives running).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

extern char** environ;

namespace dfcov::test {

// CMocka leaves a failed test by longjmp, past every destructor: the live children are also
// listed here so a teardown can still kill them (kill_all_children).
inline std::vector<pid_t>& live_children() {
  static std::vector<pid_t> pids;
  return pids;
}

inline void forget_child(pid_t pid) {
  std::vector<pid_t>& pids = live_children();
  for (std::size_t i = 0; i < pids.size(); ++i) {
    if (pids[i] == pid) {
      pids.erase(pids.begin() + static_cast<std::ptrdiff_t>(i));
      return;
    }
  }
}

inline int kill_all_children(void** = nullptr) {
  for (const pid_t pid : live_children()) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  live_children().clear();
  return 0;
}

class ChildProcess {
 public:
  // stdin_fd ≥ 0: the child's standard input (the caller keeps and closes its own copy);
  // otherwise it inherits the test's.
  ChildProcess(const std::vector<std::string>& argv, const std::string& output_path, int stdin_fd = -1)
      : output_path_(output_path) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (stdin_fd >= 0) posix_spawn_file_actions_adddup2(&actions, stdin_fd, 0);
    posix_spawn_file_actions_addopen(&actions, 1, output_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ) != 0) pid_ = -1;
    if (pid_ > 0) live_children().push_back(pid_);
    posix_spawn_file_actions_destroy(&actions);
  }
  ~ChildProcess() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      forget_child(pid_);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ChildProcess(ChildProcess&& other) noexcept
      : pid_(other.pid_), reaped_(other.reaped_), output_path_(std::move(other.output_path_)) {
    other.pid_ = -1;
  }
  ChildProcess& operator=(ChildProcess&&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  void signal(int sig) const { kill(pid_, sig); }
  // Exit status, or 128 + signal number.
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    reaped_ = true;
    forget_child(pid_);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  // True once the child has ended (then `status` as wait() gives it); never blocks.
  bool exited(int& status) {
    if (reaped_) return true;
    int raw = 0;
    if (waitpid(pid_, &raw, WNOHANG) != pid_) return false;
    reaped_ = true;
    forget_child(pid_);
    status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    return true;
  }
  std::string output() const {
    std::ifstream in(output_path_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  std::string output_path_;
};

}  // namespace dfcov::test
