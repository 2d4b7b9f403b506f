#pragma once
// The agent file (TOML, docs/processes.md) → AgentSettings. Set-up code: it allocates, and
// toml++ lives only here (never in the restricted libraries). Every key of the contract is
// read; an unknown key, a wrong type or a bad value is an error naming FILE:LINE:COLUMN.
#include <cstdint>
#include <optional>
#include <string>

#include "dfcov/agent/agent_settings.hpp"

namespace dfcov::agent {

// Command-line options override the file's values (before the whole is validated).
struct SettingsOverrides {
  std::optional<std::int64_t> agent_id;
  std::optional<std::string> can_interface;
  std::optional<std::int64_t> domain_id;
};

// Empty string: ok. Otherwise one line per problem, "FILE:LINE:COL: message".
std::string load_agent_file(const std::string& path, const SettingsOverrides& overrides, AgentSettings& out);
// The same from text already read; `source_name` is used in the messages.
std::string parse_agent_text(const std::string& text, const std::string& source_name,
                             const SettingsOverrides& overrides, AgentSettings& out);

}  // namespace dfcov::agent
