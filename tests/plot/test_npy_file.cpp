// Grids as .npy: the bytes of a small file against the NumPy format 1.0 layout written out by
// hand, so numpy.load reads what the simulator meant.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "output/npy_file.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void a_two_by_three_grid_has_the_documented_bytes(void** /*state*/) {
  const std::string path = std::filesystem::temp_directory_path() / ("dfcov-npy-" + std::to_string(::getpid()) + ".npy");
  const std::vector<double> values = {1.0, -2.0, 0.5, 0.0, 3.0, 1e300};
  assert_string_equal(dfcov::sim::write_npy_grid(path, values, 2, 3).c_str(), "");
  const std::string bytes = read_bytes(path);

  // Magic, version 1.0, header length 118 (little-endian), so that 10 + 118 = 128 bytes.
  const std::string header_dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }";
  std::string expected("\x93NUMPY\x01\x00\x76\x00", 10);
  expected += header_dict + std::string(118 - header_dict.size() - 1, ' ') + '\n';
  // 1.0 = 0x3FF0000000000000 and -2.0 = 0xC000000000000000, least significant byte first.
  expected += std::string("\x00\x00\x00\x00\x00\x00\xF0\x3F", 8);
  expected += std::string("\x00\x00\x00\x00\x00\x00\x00\xC0", 8);
  assert_int_equal(bytes.size(), 128 + 6 * 8);
  assert_memory_equal(bytes.data(), expected.data(), expected.size());
  std::filesystem::remove(path);
}

void a_wrong_size_is_refused_and_nothing_written(void** /*state*/) {
  const std::string path = std::filesystem::temp_directory_path() / ("dfcov-npy-bad-" + std::to_string(::getpid()) + ".npy");
  const std::string error = dfcov::sim::write_npy_grid(path, {1.0, 2.0, 3.0}, 2, 2);
  assert_true(error.find("3 values for a 2 x 2 grid") != std::string::npos);
  assert_false(std::filesystem::exists(path));
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(a_two_by_three_grid_has_the_documented_bytes),
      cmocka_unit_test(a_wrong_size_is_refused_and_nothing_written),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
