#pragma once
// DDS Security for a process-mode run (docs/security.md): every participant gets its own
// identity through its environment, and all of them read the one template
// config/cyclonedds-secure.xml, which names the files through ${DFCOV_PKI_DIR} and
// ${DFCOV_IDENTITY}.
#include <cstdint>
#include <string>
#include <vector>

namespace dfcov::sim {

// The configuration template the build knows (config/cyclonedds-secure.xml of this checkout).
std::string default_secure_config();

// The identity name of robot `agent_id` in the PKI ("agent-<id>"), of the simulator ("sim").
std::string agent_identity(std::uint16_t agent_id);
inline constexpr const char* kSimIdentity = "sim";

// Why `pki_dir` cannot secure a run of these agents (a missing file, named), or empty.
std::string check_pki(const std::string& pki_dir, const std::vector<std::uint16_t>& agent_ids);

// Points this process at the secure template as the simulator (CYCLONEDDS_URI, DFCOV_PKI_DIR
// as an absolute path, DFCOV_IDENTITY=sim); children inherit all but their identity.
// Empty on success.
std::string enter_secure_mode(const std::string& pki_dir, const std::string& config_path);

// The environment entry a child robot adds to what it inherits.
std::string agent_identity_env(std::uint16_t agent_id);

}  // namespace dfcov::sim
