// The agent file reader (dfagent's only configuration input) on arbitrary text. Beyond "no
// crash, no exception, no undefined behaviour": a refused file gives every problem as
// "FILE:LINE:COL: message" lines, and an accepted one gives settings that validate.
#include <cstdint>
#include <sstream>
#include <string>

#include "dfcov/agent/agent_file.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  dfcov::agent::AgentSettings settings;
  const std::string errors = dfcov::agent::parse_agent_text(text, "fuzz.toml", {}, settings);
  if (errors.empty()) {
    dfcov::fuzz::check(dfcov::agent::validate(settings) == dfcov::Status::ok, "an accepted agent file gives settings that validate");
    return 0;
  }
  std::istringstream lines(errors);
  for (std::string line; std::getline(lines, line);) dfcov::fuzz::check(line.rfind("fuzz.toml", 0) == 0, "every error line names the file", line.c_str());
  return 0;
}
