#include "scenario/file_text.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <system_error>
#include <filesystem>
#include <fstream>

namespace dfcov::sim::scenario_read {

std::optional<std::string> read_file_text(const std::string& path, std::string& reason) {
  std::error_code ec;
  // fopen would "succeed" on a directory on Linux and fail later with a confusing EISDIR.
  if (std::filesystem::is_directory(path, ec)) {
    reason = "it is a directory";
    return std::nullopt;
  }
  errno = 0;
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) {
    reason = errno != 0 ? std::strerror(errno) : "cannot open";
    return std::nullopt;
  }
  std::string text;
  char buffer[65536];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) text.append(buffer, got);
  if (std::ferror(file.get())) {
    reason = errno != 0 ? std::strerror(errno) : "read error";
    return std::nullopt;
  }
  return text;
}

std::string write_file_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return "cannot write " + path;
  out << text;
  return out ? std::string() : "error while writing " + path;
}

}  // namespace dfcov::sim::scenario_read
