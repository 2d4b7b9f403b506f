#include "processes/secure_setup.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace dfcov::sim {

std::string default_secure_config() { return DFCOV_SIM_SECURE_CONFIG; }

std::string agent_identity(std::uint16_t agent_id) { return "agent-" + std::to_string(agent_id); }

std::string agent_identity_env(std::uint16_t agent_id) { return "DFCOV_IDENTITY=" + agent_identity(agent_id); }

namespace {

std::string missing_identity(const std::filesystem::path& dir, const std::string& name) {
  for (const char* file : {"cert.pem", "key.pem", "permissions.p7s"}) {
    if (!std::filesystem::is_regular_file(dir / name / file)) return (dir / name / file).string();
  }
  return {};
}

}  // namespace

std::string check_pki(const std::string& pki_dir, const std::vector<std::uint16_t>& agent_ids) {
  const std::filesystem::path dir(pki_dir);
  if (!std::filesystem::is_directory(dir)) return "--secure " + pki_dir + ": no such folder (scripts/make-test-pki.sh makes one)";
  for (const char* file : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"}) {
    if (!std::filesystem::is_regular_file(dir / file)) return "--secure: missing " + (dir / file).string();
  }
  std::vector<std::string> names = {kSimIdentity};
  for (const std::uint16_t id : agent_ids) names.push_back(agent_identity(id));
  for (const std::string& name : names) {
    if (const std::string m = missing_identity(dir, name); !m.empty()) {
      return "--secure: missing " + m + " (make the PKI for every agent id of the scenario)";
    }
  }
  return {};
}

std::string enter_secure_mode(const std::string& pki_dir, const std::string& config_path) {
  std::error_code ec;
  const std::filesystem::path pki = std::filesystem::absolute(pki_dir, ec);
  if (ec) return "--secure " + pki_dir + ": " + ec.message();
  if (!std::filesystem::is_regular_file(config_path)) return "secure DDS configuration " + config_path + " not found";
  const std::string uri = "file://" + std::filesystem::absolute(config_path, ec).string();
  // The secure file replaces any CYCLONEDDS_URI of the caller: a plain one would leave the run
  // unprotected without saying so.
  if (setenv("CYCLONEDDS_URI", uri.c_str(), 1) != 0 || setenv("DFCOV_PKI_DIR", pki.c_str(), 1) != 0 ||
      setenv("DFCOV_IDENTITY", kSimIdentity, 1) != 0) {
    return "cannot set the secure DDS environment";
  }
  return {};
}

}  // namespace dfcov::sim
