#pragma once
// A process-mode run for dfmonitor's test: `dfsim run --mode processes --actuation ideal` in a
// process group of its own (so its dfagents can be found among its children and nothing outlives
// the test), and one of its agents killed on demand.
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "test_children.hpp"

namespace dfcov::test {

// The command line of a process, its arguments separated by NULs ("" if it is gone).
inline std::string read_cmdline(pid_t pid) {
  const int fd = open(("/proc/" + std::to_string(pid) + "/cmdline").c_str(), O_RDONLY);
  if (fd < 0) return {};
  std::string text;
  char buffer[4096];
  for (ssize_t n; (n = read(fd, buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
  close(fd);
  return text;
}

class FleetRun {
 public:
  // dfsim run SCENARIO --out DIR --mode processes --actuation ideal --domain-id D --quiet,
  // its output in DIR/dfsim.log.
  FleetRun(const std::string& scenario, const std::string& out_dir, std::uint32_t domain_id) {
    const std::string log = out_dir + "/dfsim.log";
    std::vector<std::string> args = {DFCOV_DFSIM_PATH, "run", scenario, "--out", out_dir,
                                     "--mode", "processes", "--actuation", "ideal",
                                     "--domain-id", std::to_string(domain_id), "--quiet"};
    std::fflush(nullptr);  // or the child repeats what is still buffered
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      std::FILE* f = std::freopen(log.c_str(), "w", stdout);
      if (f == nullptr || dup2(fileno(stdout), STDERR_FILENO) < 0) _exit(126);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    if (pid_ > 0) {
      setpgid(pid_, pid_);  // also here: whichever runs first, the group exists
      test_children().push_back(-pid_);
    }
  }
  ~FleetRun() { kill_all(); }
  FleetRun(const FleetRun&) = delete;
  FleetRun& operator=(const FleetRun&) = delete;

  bool started() const { return pid_ > 0; }

  // The pid of the dfagent child whose agent file is agents/agent_<id>.toml; -1 if none.
  pid_t agent_pid(int agent_id) const {
    const std::string file = "agent_" + std::to_string(agent_id) + ".toml";
    DIR* proc = opendir("/proc");
    if (proc == nullptr) return -1;
    pid_t found = -1;
    while (dirent* e = readdir(proc)) {
      const pid_t pid = static_cast<pid_t>(std::atol(e->d_name));
      if (pid <= 0 || getpgid(pid) != pid_) continue;
      const std::string cmdline = read_cmdline(pid);
      if (cmdline.find("dfagent") != std::string::npos && cmdline.find(file) != std::string::npos) found = pid;
    }
    closedir(proc);
    return found;
  }

  // SIGINT to dfsim: it stops its agents and writes its outputs.
  void interrupt() const {
    if (pid_ > 0 && !reaped_) kill(pid_, SIGINT);
  }

  // dfsim's exit status within timeout_s, or -1 (and the group killed).
  int wait(double timeout_s) {
    if (pid_ <= 0 || reaped_) return -1;
    for (double waited_s = 0.0; waited_s < timeout_s; waited_s += 0.05) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        reaped_ = true;
        kill(-pid_, SIGKILL);  // an agent dfsim left behind
        forget_test_child(-pid_);
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      usleep(50'000);
    }
    kill_all();
    return -1;
  }

  // Every process of the run, dfsim and its agents.
  void kill_all() {
    if (pid_ <= 0) return;
    if (reaped_) return;
    kill(-pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    reaped_ = true;
    forget_test_child(-pid_);
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
};

}  // namespace dfcov::test
