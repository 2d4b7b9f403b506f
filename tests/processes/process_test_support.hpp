#pragma once
// Runs dfsim as a child (in-process or process mode) on a test scenario and reads its outputs.
// The test program itself runs under scripts/run-with-vcan.sh, so dfsim finds its vcan
// interfaces in DFCOV_VCAN_PREFIX and does not need to re-execute itself.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace dfcov::test {

inline std::string scenario_path(const char* file) { return std::string(DFCOV_PROCESS_SCENARIO_DIR) + "/" + file; }
inline std::string repo_scenario_path(const char* file) { return std::string(DFCOV_SCENARIO_DIR) + "/" + file; }

// A fresh output folder under TMPDIR (kept afterwards for inspection; the path is printed).
inline std::string fresh_out_dir(const char* tag) {
  const char* tmp = std::getenv("TMPDIR");
  // The pid alone repeats under user-mode Linux (every boot starts alike): add the time.
  std::string dir = std::string(tmp != nullptr ? tmp : "/tmp") + "/dfcov-processes-" + tag + "-" +
                    std::to_string(getpid()) + "-" + std::to_string(std::time(nullptr));
  std::string command = "rm -rf '" + dir + "' && mkdir -p '" + dir + "'";
  if (std::system(command.c_str()) != 0) return {};
  return dir;
}

// dfsim run SCENARIO --out DIR --mode MODE --quiet [EXTRA ...]; its output in DIR/dfsim.log.
// Exit status.
inline int run_dfsim(const std::string& scenario, const std::string& out_dir, const std::string& mode,
                     const std::vector<std::string>& extra = {}) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);  // the log goes there before dfsim makes it
  const std::string log = out_dir + "/dfsim.log";
  std::printf("dfsim %s %s -> %s\n", mode.c_str(), scenario.c_str(), out_dir.c_str());
  std::fflush(stdout);
  std::vector<std::string> args = {"dfsim", "run", scenario, "--out", out_dir, "--mode", mode, "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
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
    std::printf("dfsim failed (%d):\n", code);
    std::ifstream in(log);
    std::string line;
    while (std::getline(in, line)) std::printf("  %s\n", line.c_str());
  }
  return code;
}

inline nlohmann::json read_summary(const std::string& out_dir) {
  std::ifstream in(out_dir + "/summary.json");
  if (!in) return nlohmann::json();
  return nlohmann::json::parse(in, nullptr, false);
}

// A CSV with a header line, as rows of column → text.
inline std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::vector<std::map<std::string, std::string>> rows;
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& text) {
    std::vector<std::string> cells;
    std::stringstream ss(text);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    return cells;
  };
  if (!std::getline(in, line)) return rows;
  header = split(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

inline double number(const std::map<std::string, std::string>& row, const char* column) {
  const auto it = row.find(column);
  return it == row.end() ? std::nan("") : std::stod(it->second);
}

// How far each agent of a run ended from where it started (agents.csv), by id.
inline std::map<std::string, double> start_to_end_m(const std::string& out_dir) {
  std::map<std::string, std::pair<double, double>> first, last;
  for (const auto& row : read_csv(out_dir + "/agents.csv")) {
    const std::pair<double, double> p{number(row, "x"), number(row, "y")};
    if (first.count(row.at("id")) == 0) first[row.at("id")] = p;
    last[row.at("id")] = p;
  }
  std::map<std::string, double> moved_m;
  for (const auto& [id, p0] : first) moved_m[id] = std::hypot(last[id].first - p0.first, last[id].second - p0.second);
  return moved_m;
}

}  // namespace dfcov::test
