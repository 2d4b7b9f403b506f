// dfsim sweep end to end: the cartesian product of the axes runs, each run's folder keeps the
// exact scenario it ran, the table holds the overrides and the figures, and a key the loader
// does not know stops the sweep before anything runs.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

namespace fs = std::filesystem;


std::string scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("dfcov-sweep-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

int run_command(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  print_message("no column '%s' in results.csv\n", name.c_str());
  fail();
  return 0;
}

void a_two_by_two_sweep_runs_every_combination(void** /*state*/) {
  const std::string dir = scratch("grid");
  const std::string scenario = DFCOV_TWO_AGENTS_SCENARIO;
  const std::string out = dir + "/out";
  const int rc = run_command(std::string(DFCOV_DFSIM_PATH) + " sweep " + scenario +
                             " --set time.duration_s=2,3 --set defaults.limits.max_speed_mps=0.5,2.0 --jobs 2 --out " + out +
                             " > " + dir + "/stdout.txt 2> " + dir + "/stderr.txt");
  assert_int_equal(rc, 0);

  const auto rows = read_csv(out + "/results.csv");
  assert_int_equal(rows.size(), 5);
  const auto& header = rows[0];
  assert_string_equal(header[0].c_str(), "run");
  assert_string_equal(header[1].c_str(), "time.duration_s");
  assert_string_equal(header[2].c_str(), "defaults.limits.max_speed_mps");
  assert_string_equal(header[3].c_str(), "status");
  const std::size_t simulated = column(header, "simulated_s");
  const std::size_t xi = column(header, "final.xi");
  const char* expected[4][2] = {{"2", "0.5"}, {"2", "2.0"}, {"3", "0.5"}, {"3", "2.0"}};
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& row = rows[k + 1];
    assert_string_equal(row[0].c_str(), ("run_00" + std::to_string(k)).c_str());
    assert_string_equal(row[1].c_str(), expected[k][0]);
    assert_string_equal(row[2].c_str(), expected[k][1]);
    assert_string_equal(row[3].c_str(), "0");
    // The override reached the run: it simulated for exactly the duration it was given.
    assert_true(std::fabs(std::strtod(row[simulated].c_str(), nullptr) - std::strtod(expected[k][0], nullptr)) < 1e-9);

    // The folder keeps the exact scenario, which reads back to the same values.
    const std::string folder = out + "/run_00" + std::to_string(k);
    const dfcov::sim::ScenarioLoad kept = dfcov::sim::load_scenario_file(folder + "/scenario.toml");
    assert_true(kept.scenario.has_value());
    assert_true(kept.scenario->duration_s == std::strtod(expected[k][0], nullptr));
    assert_true(kept.scenario->agents[0].config.limits.max_speed_mps == std::strtod(expected[k][1], nullptr));
    assert_true(fs::exists(folder + "/summary.json") && fs::exists(folder + "/log.txt"));
  }
  // The speed limit changed the behaviour: faster agents cover more in the same time.
  assert_true(std::strtod(rows[2][xi].c_str(), nullptr) < 0.99 * std::strtod(rows[1][xi].c_str(), nullptr));
  assert_true(std::strtod(rows[4][xi].c_str(), nullptr) < 0.99 * std::strtod(rows[3][xi].c_str(), nullptr));

  std::ifstream png(out + "/sweep.png", std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  assert_true(png && std::string(magic + 1, 3) == "PNG");
  fs::remove_all(dir);
}

void an_unknown_key_runs_nothing(void** /*state*/) {
  const std::string dir = scratch("unknown");
  const std::string scenario = DFCOV_TWO_AGENTS_SCENARIO;
  const std::string out = dir + "/out";
  const int rc = run_command(std::string(DFCOV_DFSIM_PATH) + " sweep " + scenario +
                             " --set time.duration_z=2,3 --out " + out + " > /dev/null 2> " + dir + "/stderr.txt");
  assert_int_equal(rc, 2);
  std::ifstream in(dir + "/stderr.txt");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  assert_true(text.find("--set time.duration_z=2: unknown key 'duration_z' in time (did you mean 'duration_s'?)") !=
              std::string::npos);
  assert_true(text.find("nothing was run") != std::string::npos);
  assert_false(fs::exists(out + "/run_000"));
  // A malformed axis is refused before any loading.
  assert_int_equal(run_command(std::string(DFCOV_DFSIM_PATH) + " sweep " + scenario + " --set time.duration_s=1,,2 --out " +
                               out + " > /dev/null 2>&1"),
                   2);
  fs::remove_all(dir);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(a_two_by_two_sweep_runs_every_combination),
      cmocka_unit_test(an_unknown_key_runs_nothing),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
