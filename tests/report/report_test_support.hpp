#pragma once
// Helpers of the report tests: run a program (dfsim, Chromium) as a child with its output in a
// log file, read files and CSVs, pick an element's attributes out of a dumped DOM, and read the
// shape of a .npy file. Plain C++17 and POSIX; the tests read what a person would open.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace dfcov::test {

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A fresh folder under TMPDIR (kept afterwards for inspection; the tests print it).
inline std::string fresh_out_dir(const char* tag) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = std::string(tmp != nullptr ? tmp : "/tmp") + "/dfcov-report-" + tag + "-" +
                          std::to_string(getpid()) + "-" + std::to_string(std::time(nullptr));
  const std::string command = "rm -rf '" + dir + "' && mkdir -p '" + dir + "'";
  if (std::system(command.c_str()) != 0) return {};
  return dir;
}

// Runs argv (argv[0] a path) with stdout into `log` and stderr into `err_log` (the same file when
// empty); the exit status (128 + signal when killed, -1 when it could not be waited for).
// `seconds` reports the wall time.
inline int run_program(const std::vector<std::string>& args, const std::string& log, double* seconds = nullptr,
                       const std::string& err_log = {}) {
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  std::fflush(stdout);  // or the child would print what this process has buffered again
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* f = std::freopen(log.c_str(), "w", stdout);
    if (f == nullptr) _exit(126);
    if (err_log.empty() ? dup2(fileno(stdout), STDERR_FILENO) < 0 : std::freopen(err_log.c_str(), "w", stderr) == nullptr) {
      _exit(126);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) != pid) return -1;
  if (seconds != nullptr) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (code != 0) {
    std::printf("%s failed (%d); its output:\n", args[0].c_str(), code);
    std::istringstream lines(read_file(err_log.empty() ? log : err_log));
    std::string line;
    while (std::getline(lines, line)) std::printf("  %s\n", line.c_str());
  }
  return code;
}

// dfsim run SCENARIO --out DIR --quiet [EXTRA ...]; its output in DIR/dfsim.log.
inline int run_dfsim(const std::string& scenario, const std::string& out_dir, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {DFCOV_DFSIM_PATH, "run", scenario, "--out", out_dir, "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  std::printf("dfsim run %s -> %s\n", scenario.c_str(), out_dir.c_str());
  return run_program(args, out_dir + "/dfsim.log");
}

// Headless Chromium on a local file, as a person's browser would open it: no sandbox (tests run
// as root), no GPU, its own profile folder so that parallel runs do not share one, and a budget
// of virtual time so that the page's script has finished before the DOM or the picture is taken.
inline std::vector<std::string> chromium_args(const std::string& profile_dir) {
  return {"/usr/bin/timeout", "180", DFCOV_CHROMIUM_PATH, "--headless=new", "--no-sandbox", "--disable-gpu",
          "--hide-scrollbars", "--no-first-run", "--user-data-dir=" + profile_dir, "--virtual-time-budget=5000"};
}

// The DOM after the page's script ran (chromium --dump-dom); empty when Chromium failed.
inline std::string dumped_dom(const std::string& html, const std::string& work_dir, double* seconds = nullptr) {
  std::vector<std::string> args = chromium_args(work_dir + "/chromium-profile");
  args.push_back("--dump-dom");
  args.push_back("file://" + html);
  // stdout is the DOM; Chromium's own messages go to a log beside it.
  const std::string dom = work_dir + "/dom.html";
  if (run_program(args, dom, seconds, work_dir + "/chromium-dom.log") != 0) return {};
  return read_file(dom);
}

// The opening tag of the element with this id ("<div id=... data-x=\"1\">"), or empty.
inline std::string opening_tag(const std::string& dom, const std::string& id) {
  const std::size_t at = dom.find("id=\"" + id + "\"");
  if (at == std::string::npos) return {};
  const std::size_t start = dom.rfind('<', at);
  const std::size_t end = dom.find('>', at);
  return start == std::string::npos || end == std::string::npos ? std::string() : dom.substr(start, end - start + 1);
}

// The text between the element's opening tag and the next '<' (its leading text).
inline std::string leading_text(const std::string& dom, const std::string& id) {
  const std::string tag = opening_tag(dom, id);
  if (tag.empty()) return {};
  const std::size_t from = dom.find(tag) + tag.size();
  return dom.substr(from, dom.find('<', from) - from);
}

// name="value" pairs of an opening tag (Chromium writes every attribute with double quotes).
inline std::map<std::string, std::string> attributes(const std::string& tag) {
  std::map<std::string, std::string> out;
  std::size_t at = 0;
  while ((at = tag.find("=\"", at)) != std::string::npos) {
    std::size_t name_start = tag.rfind(' ', at);
    const std::string name = tag.substr(name_start + 1, at - name_start - 1);
    const std::size_t value_end = tag.find('"', at + 2);
    out[name] = tag.substr(at + 2, value_end - at - 2);
    at = value_end + 1;
  }
  return out;
}

inline std::vector<std::string> split(const std::string& text, char by) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, by)) parts.push_back(part);
  return parts;
}

// A CSV with a header line, as rows of column → text (the simulator never quotes numbers).
inline std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::vector<std::map<std::string, std::string>> rows;
  std::istringstream in(read_file(path));
  std::string line;
  if (!std::getline(in, line)) return rows;
  const std::vector<std::string> header = split(line, ',');
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line, ',');
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

// The shape (rows, cols) in a .npy file's header, or (-1, -1).
inline std::pair<int, int> npy_shape(const std::string& path) {
  const std::string bytes = read_file(path);
  const std::size_t at = bytes.find("'shape': (");
  if (bytes.rfind("\x93NUMPY", 0) != 0 || at == std::string::npos) return {-1, -1};
  int rows = -1;
  int cols = -1;
  if (std::sscanf(bytes.c_str() + at, "'shape': (%d, %d)", &rows, &cols) != 2) return {-1, -1};
  return {rows, cols};
}

}  // namespace dfcov::test
