#include "processes/agent_process.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <sched.h>
#include <fstream>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace dfcov::sim {

namespace {

// This environment with `extra` ("NAME=value") added or replacing entries of the same name;
// built before fork, since the child may only make async-signal-safe calls.
std::vector<std::string> child_environment(const std::vector<std::string>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    bool replaced = false;
    for (const std::string& x : extra) replaced = replaced || x.substr(0, x.find('=')) == name;
    if (!replaced) env.push_back(entry);
  }
  env.insert(env.end(), extra.begin(), extra.end());
  return env;
}

}  // namespace

std::string AgentProcess::start(const std::string& executable, const std::vector<std::string>& args,
                                const std::string& log_path, const std::vector<std::string>& extra_env,
                                const std::string& netns) {
  if (!reaped_) return "agent already running";
  if (access(executable.c_str(), X_OK) != 0) return "cannot execute " + executable + ": " + std::strerror(errno);
  // Opened here: the child may only make async-signal-safe calls, and setns(2) is one.
  int netns_fd = -1;
  if (!netns.empty()) {
    const std::string path = "/run/netns/" + netns;
    netns_fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (netns_fd < 0) return "network namespace " + path + ": " + std::strerror(errno) + " (ip netns add " + netns + ")";
  }
  const int log_fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) {
    if (netns_fd >= 0) close(netns_fd);
    return "cannot write " + log_path + ": " + std::strerror(errno);
  }
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(executable.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::vector<std::string> env = child_environment(extra_env);
  std::vector<char*> envp;
  for (const std::string& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    close(log_fd);
    if (netns_fd >= 0) close(netns_fd);
    return std::string("fork failed: ") + std::strerror(errno);
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    dup2(log_fd, STDOUT_FILENO);
    dup2(log_fd, STDERR_FILENO);
    const int null_fd = open("/dev/null", O_RDONLY);
    if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
    if (netns_fd >= 0 && setns(netns_fd, CLONE_NEWNET) != 0) _exit(126);
    execve(executable.c_str(), argv.data(), envp.data());
    _exit(127);
  }
  close(log_fd);
  if (netns_fd >= 0) close(netns_fd);
  pid_ = pid;
  reaped_ = false;
  exit_status_ = -1;
  return {};
}

bool AgentProcess::alive() {
  if (reaped_) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    reaped_ = true;
    exit_status_ = status;
    return false;
  }
  return true;
}

long AgentProcess::peak_rss_kb() const {
  if (reaped_) return 0;
  std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      long kb = 0;
      in >> kb;
      return kb;
    }
    std::string rest;
    std::getline(in, rest);
  }
  return 0;
}

void AgentProcess::kill_now() {
  if (!alive()) return;
  ::kill(pid_, SIGKILL);
  int status = 0;
  if (waitpid(pid_, &status, 0) == pid_) exit_status_ = status;
  reaped_ = true;
}

void AgentProcess::stop(double grace_s) {
  if (!alive()) return;
  ::kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (!alive()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill_now();
}

}  // namespace dfcov::sim
