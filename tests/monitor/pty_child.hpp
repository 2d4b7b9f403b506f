#pragma once
// A program run in a pseudo-terminal (forkpty), as an operator runs dfmonitor: it sees a
// terminal (isatty, a window size) and draws with cursor control. The test reads what it drew.
// The child is killed and reaped when the handle goes, or by kill_test_children() in a teardown.
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "test_children.hpp"

namespace dfcov::test {

class PtyChild {
 public:
  PtyChild(const std::vector<std::string>& argv, unsigned short columns, unsigned short rows) {
    winsize size{};
    size.ws_col = columns;
    size.ws_row = rows;
    std::fflush(nullptr);  // or the child repeats what is still buffered
    pid_ = forkpty(&master_, nullptr, nullptr, &size);
    if (pid_ == 0) {
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    if (pid_ > 0) test_children().push_back(pid_);
  }
  ~PtyChild() { kill_now(); }
  PtyChild(const PtyChild&) = delete;
  PtyChild& operator=(const PtyChild&) = delete;

  bool started() const { return pid_ > 0 && master_ >= 0; }
  pid_t pid() const { return pid_; }
  void signal(int sig) const {
    if (pid_ > 0 && !reaped_) kill(pid_, sig);
  }

  // Reads what the child wrote until timeout_s passes or the terminal closes; appends it to
  // output(). False once the child has closed its side.
  bool read_for(double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < until) {
      pollfd p{master_, POLLIN, 0};
      const int left_ms = static_cast<int>(
          std::chrono::duration<double, std::milli>(until - std::chrono::steady_clock::now()).count());
      if (poll(&p, 1, left_ms > 0 ? left_ms : 0) <= 0) continue;
      char buffer[4096];
      const ssize_t n = read(master_, buffer, sizeof buffer);
      if (n <= 0) return false;  // EIO: the child's side is closed
      output_.append(buffer, static_cast<std::size_t>(n));
    }
    return true;
  }
  const std::string& output() const { return output_; }

  // Exit status, or 128 + signal number; reads the rest of the output first.
  int wait() {
    while (read_for(0.1)) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) return finish(status);
    }
    int status = 0;
    if (waitpid(pid_, &status, 0) != pid_) return -1;
    return finish(status);
  }

  void kill_now() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      reaped_ = true;
      forget_test_child(pid_);
    }
    if (master_ >= 0) {
      close(master_);
      master_ = -1;
    }
  }

 private:
  int finish(int status) {
    reaped_ = true;
    forget_test_child(pid_);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

  pid_t pid_ = -1;
  int master_ = -1;
  bool reaped_ = false;
  std::string output_;
};

}  // namespace dfcov::test
