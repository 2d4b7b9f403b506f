#include "sweep/sweep_runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <map>

extern char** environ;

namespace dfcov::sim {

namespace {

// The child writes its progress and messages to run_NNN/log.txt.
pid_t start_run(const SweepRun& run, const std::string& scenario_path, const SweepRunOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(run.folder, ec);
  if (ec) return -1;
  std::vector<std::string> args = {options.dfsim_executable, "run", scenario_path, "--out", run.folder, "--quiet"};
  args.insert(args.end(), options.run_flags.begin(), options.run_flags.end());
  for (const ScenarioOverride& o : run.overrides) {
    args.push_back("--set");
    args.push_back(o.key + '=' + o.value);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  const std::string log = run.folder + "/log.txt";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, STDIN_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

int exit_status(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return 128 + WTERMSIG(wait_status);
  return -1;
}

}  // namespace

std::vector<int> run_sweep(const SweepPlan& plan, const SweepRunOptions& options, const SweepProgress& progress) {
  std::vector<int> status(plan.runs.size(), -1);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  std::size_t finished = 0;
  const std::size_t jobs = options.jobs > 0 ? static_cast<std::size_t>(options.jobs) : 1;
  while (finished < plan.runs.size()) {
    while (running.size() < jobs && next < plan.runs.size()) {
      const pid_t pid = start_run(plan.runs[next], plan.scenario_path, options);
      if (pid > 0) {
        running[pid] = next;
      } else {
        ++finished;
        if (progress) progress(next, -1, finished);
      }
      ++next;
    }
    if (running.empty()) continue;
    int wait_status = 0;
    const pid_t pid = waitpid(-1, &wait_status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;  // no children left that we know of: nothing more will finish
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    status[it->second] = exit_status(wait_status);
    ++finished;
    if (progress) progress(it->second, status[it->second], finished);
    running.erase(it);
  }
  return status;
}

}  // namespace dfcov::sim
