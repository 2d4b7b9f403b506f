#pragma once
// Reading and writing a whole text file, with the reason when that fails.
#include <optional>
#include <string>

namespace dfcov::sim::scenario_read {

// The file's bytes, or nullopt with `reason` set ("No such file or directory").
std::optional<std::string> read_file_text(const std::string& path, std::string& reason);

// Writes `text` as the whole file (bytes as given). Empty on success, else a message that names
// the file.
std::string write_file_text(const std::string& path, const std::string& text);

}  // namespace dfcov::sim::scenario_read
