#pragma once
// One dfagent child process: started with its config, its output in a log file, and always
// ended by us (SIGTERM, then SIGKILL), so a run never leaves processes behind. The child also
// gets SIGKILL if dfsim itself dies (PR_SET_PDEATHSIG).
#include <string>
#include <sys/types.h>
#include <vector>

namespace dfcov::sim {

class AgentProcess {
 public:
  AgentProcess() = default;
  ~AgentProcess() { stop(); }
  AgentProcess(const AgentProcess&) = delete;
  AgentProcess& operator=(const AgentProcess&) = delete;

  // Empty on success, else what failed. `extra_env` ("NAME=value") is added to (or replaces in)
  // the environment the child inherits. `netns`: the name of a network namespace
  // (/run/netns/<name>, `ip netns add`) the child runs in, as a robot on its own host would;
  // "" = ours.
  std::string start(const std::string& executable, const std::vector<std::string>& args, const std::string& log_path,
                    const std::vector<std::string>& extra_env = {}, const std::string& netns = {});
  // True while the child has not exited (reaps it when it has).
  bool alive();
  // The child's peak resident set (VmHWM) in kB while it runs; 0 when it cannot be read.
  long peak_rss_kb() const;
  // Hard kill now (the fault agent_stops).
  void kill_now();
  // SIGTERM, then SIGKILL after grace_s; reaps. Idempotent.
  void stop(double grace_s = 2.0);

  pid_t pid() const { return pid_; }
  int exit_status() const { return exit_status_; }  // waitpid status, -1 while unknown

 private:
  pid_t pid_ = -1;
  bool reaped_ = true;
  int exit_status_ = -1;
};

}  // namespace dfcov::sim
