// dfsim compare (report/run_comparison.cpp): two finished runs' CSV files give the two
// comparison pictures; a missing file, a missing column and a cell that is not a number are
// refused with the file (and line) named.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "report/run_comparison.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

namespace fs = std::filesystem;

std::string scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("dfcov-compare-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

bool is_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in && std::string(magic + 1, 3) == "PNG";
}

void two_runs_give_both_pictures(void** /*state*/) {
  const std::string a = scratch("a");
  const std::string b = scratch("b");
  for (const std::string& dir : {a, b}) {
    write(dir + "/metrics.csv", "t,xi,xi_norm,covered_fraction\n0,10,1,0\n1,5,0.5,0.4\n2,1,0.1,0.9\n");
    write(dir + "/connectivity.csv", "t,lambda2_true,min_distance_m\n0,1.5,3\n1,0.8,4\n2,0,5\n");
  }
  const std::string out = scratch("out");
  std::string error;
  const auto files = dfcov::sim::write_run_comparison({{a, "on"}, {b, ""}}, out, error);
  assert_true(error.empty());
  assert_int_equal(files.size(), 2);
  assert_true(is_png(out + "/xi_compare.png"));
  assert_true(is_png(out + "/lambda2_compare.png"));
}

void broken_inputs_are_named(void** /*state*/) {
  const std::string out = scratch("out2");
  std::string error;
  (void)dfcov::sim::write_run_comparison({{scratch("empty"), ""}}, out, error);
  assert_true(error.find("metrics.csv: cannot be read") != std::string::npos);

  const std::string bad = scratch("bad");
  write(bad + "/metrics.csv", "t,xi\n0,1\n");
  error.clear();
  (void)dfcov::sim::write_run_comparison({{bad, ""}}, out, error);
  assert_true(error.find("no column 'xi_norm'") != std::string::npos);

  write(bad + "/metrics.csv", "t,xi_norm\n0,1\n1,abc\n");
  error.clear();
  (void)dfcov::sim::write_run_comparison({{bad, ""}}, out, error);
  assert_true(error.find("metrics.csv:3: 'abc' is not a number") != std::string::npos);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(two_runs_give_both_pictures),
      cmocka_unit_test(broken_inputs_are_named),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
