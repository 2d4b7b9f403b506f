#pragma once
// Runs `dfsim run` as a child of a campaign test, its output in OUT/dfsim.log, and makes fresh
// output folders under TMPDIR (kept for inspection; the paths are printed).
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace dfcov::campaign {

inline std::string fresh_dir(const std::string& tag) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = std::string(tmp != nullptr ? tmp : "/tmp") + "/dfcov-campaign-" + tag + "-" +
                          std::to_string(getpid()) + "-" + std::to_string(std::time(nullptr));
  const std::string command = "rm -rf '" + dir + "' && mkdir -p '" + dir + "'";
  return std::system(command.c_str()) == 0 ? dir : std::string();
}

// dfsim run SCENARIO --out DIR --quiet ARGS...; the exit status (128 + signal if killed).
inline int run_dfsim(const std::string& scenario, const std::string& out_dir, const std::vector<std::string>& args) {
  std::vector<std::string> all = {"dfsim", "run", scenario, "--out", out_dir, "--quiet"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);  // the log goes there before dfsim makes it
  const std::string log = out_dir + "/dfsim.log";
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* f = std::freopen(log.c_str(), "w", stdout);
    if (f == nullptr || dup2(fileno(stdout), STDERR_FILENO) < 0) _exit(126);
    execv(DFCOV_DFSIM_PATH, argv.data());
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) != pid) return -1;
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (code != 0) {
    std::printf("dfsim %s failed (%d):\n", scenario.c_str(), code);
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);) std::printf("  %s\n", line.c_str());
  }
  return code;
}

}  // namespace dfcov::campaign
