#include "dfcov/dds/partitions.hpp"

#include <cstring>

namespace dfcov::dds {

std::string agent_partition(std::uint16_t agent_id) { return kAgentPartitionPrefix + std::to_string(agent_id); }
std::string sensor_partition(std::uint16_t agent_id) { return kSensorPartitionPrefix + std::to_string(agent_id); }

std::optional<std::uint16_t> agent_of_partition(const char* name) {
  if (name == nullptr) return std::nullopt;
  const std::size_t prefix_len = std::strlen(kAgentPartitionPrefix);
  if (std::strncmp(name, kAgentPartitionPrefix, prefix_len) != 0) return std::nullopt;
  const char* digits = name + prefix_len;
  const std::size_t n = std::strlen(digits);
  // One spelling per id: "07" would be a second partition for agent 7.
  if (n == 0 || n > 5 || (n > 1 && digits[0] == '0')) return std::nullopt;
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (digits[i] < '0' || digits[i] > '9') return std::nullopt;
    id = id * 10 + static_cast<std::uint32_t>(digits[i] - '0');
  }
  if (id > 65535) return std::nullopt;
  return static_cast<std::uint16_t>(id);
}

}  // namespace dfcov::dds
