#pragma once
// A child process whose standard input the test holds, as an operator's console: a pipe the
// test writes lines into and can close (end of input), or /dev/null. The rest is ChildProcess
// (tests/vcan/child_process.hpp): output to a file, listed for kill_all_children().
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace dfcov::test {

class ConsoleChild {
 public:
  enum class Input { pipe, dev_null };

  ConsoleChild(const std::vector<std::string>& argv, const std::string& output_path, Input input = Input::pipe)
      : child_(argv, output_path, open_input(input)) {
    if (stdin_fd_ >= 0) close(stdin_fd_);  // the child has its own copy
    stdin_fd_ = -1;
  }
  ~ConsoleChild() { close_input(); }
  ConsoleChild(const ConsoleChild&) = delete;
  ConsoleChild& operator=(const ConsoleChild&) = delete;

  bool started() const { return child_.started(); }
  pid_t pid() const { return child_.pid(); }
  // One line, newline added. False when it could not be written (input closed, child gone).
  bool say(const std::string& line) const {
    if (write_fd_ < 0) return false;
    const std::string text = line + "\n";
    return write(write_fd_, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  }
  void close_input() {
    if (write_fd_ >= 0) close(write_fd_);
    write_fd_ = -1;
  }
  void signal(int sig) const { child_.signal(sig); }
  int wait() { return child_.wait(); }
  // False once the child has ended (it is reaped then).
  bool running() {
    int status = 0;
    return !child_.exited(status);
  }
  // User + system CPU seconds the child has used (/proc/<pid>/stat), -1 when unreadable.
  double cpu_s() const {
    std::ifstream in("/proc/" + std::to_string(pid()) + "/stat");
    std::string text;
    std::getline(in, text);  // one line
    const std::size_t after_name = text.rfind(')');
    if (after_name == std::string::npos) return -1.0;
    std::istringstream fields(text.substr(after_name + 2));
    std::string field;
    long long utime = 0;
    long long stime = 0;
    for (int i = 3; i <= 15 && fields >> field; ++i) {  // fields 14, 15: utime, stime in ticks
      if (i == 14) utime = std::stoll(field);
      if (i == 15) stime = std::stoll(field);
    }
    return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
  }
  std::string output() const { return child_.output(); }

 private:
  // The read end for the child (kept in stdin_fd_ until it has been spawned).
  int open_input(Input input) {
    if (input == Input::pipe) {
      int fds[2];
      // Close-on-exec: the child must not inherit the write end, or it would never see EOF.
      if (pipe2(fds, O_CLOEXEC) != 0) return -1;
      stdin_fd_ = fds[0];
      write_fd_ = fds[1];
    } else {
      stdin_fd_ = open("/dev/null", O_RDONLY | O_CLOEXEC);
    }
    return stdin_fd_;
  }

  int stdin_fd_ = -1;  // declared before child_: open_input() sets both fds first
  int write_fd_ = -1;
  ChildProcess child_;
};

}  // namespace dfcov::test
