#include "output/npy_file.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>

namespace dfcov::sim {

namespace {

// The format stores numbers little-endian whatever the host; build the bytes explicitly.
void append_le64(std::string& out, double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  for (int k = 0; k < 8; ++k) out.push_back(static_cast<char>((bits >> (8 * k)) & 0xFFu));
}

}  // namespace

std::string write_npy_grid(const std::string& path, const std::vector<double>& values, int rows, int cols) {
  if (rows < 0 || cols < 0 || values.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)) {
    return path + ": " + std::to_string(values.size()) + " values for a " + std::to_string(rows) + " x " +
           std::to_string(cols) + " grid";
  }
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(rows) + ", " +
                       std::to_string(cols) + "), }";
  // Magic (6) + version (2) + length (2) + header + '\n' is padded to a multiple of 64 so the
  // data is aligned for memory mapping.
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  std::string bytes("\x93NUMPY\x01\x00", 8);
  bytes.push_back(static_cast<char>(header.size() & 0xFFu));
  bytes.push_back(static_cast<char>((header.size() >> 8) & 0xFFu));
  bytes += header;
  bytes.reserve(bytes.size() + 8 * values.size());
  for (const double v : values) append_le64(bytes, v);
  std::ofstream out(path, std::ios::binary);
  if (!out) return "cannot write " + path;
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return out ? std::string() : "error while writing " + path;
}

}  // namespace dfcov::sim
