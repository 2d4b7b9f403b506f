#pragma once
// Reading a whole text file, with the system's reason when that fails.
#include <optional>
#include <string>

namespace dfcov::sim::scenario_read {

// The file's bytes, or nullopt with `reason` set ("No such file or directory").
std::optional<std::string> read_file_text(const std::string& path, std::string& reason);

}  // namespace dfcov::sim::scenario_read
