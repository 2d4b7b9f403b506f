#include "launcher/dds_environment.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace dfcov::launcher {

namespace {

namespace fs = std::filesystem;

std::string missing_pki_file(const fs::path& pki, const std::string& identity) {
  for (const char* file : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"}) {
    if (!fs::is_regular_file(pki / file)) return (pki / file).string();
  }
  for (const char* file : {"cert.pem", "key.pem", "permissions.p7s"}) {
    if (!fs::is_regular_file(pki / identity / file)) return (pki / identity / file).string();
  }
  return {};
}

std::string uri_of(const std::string& path) {
  std::error_code ec;
  return "file://" + fs::absolute(path, ec).string();
}

}  // namespace

std::string enter_dds_environment(const DdsEnvironment& env) {
  std::string config = env.config_path;
  if (!config.empty() && !fs::is_regular_file(config)) return "--config " + config + ": no such file";
  if (!env.pki_dir.empty()) {
    if (!fs::is_directory(env.pki_dir))
      return "--secure " + env.pki_dir + ": no such folder (scripts/make-test-pki.sh makes one)";
    if (const std::string m = missing_pki_file(env.pki_dir, env.identity); !m.empty()) return "--secure: missing " + m;
    if (config.empty()) config = env.secure_config;
    if (!fs::is_regular_file(config)) return "secure DDS configuration " + config + " not found";
    std::error_code ec;
    const fs::path pki = fs::absolute(env.pki_dir, ec);
    if (ec) return "--secure " + env.pki_dir + ": " + ec.message();
    if (setenv("DFCOV_PKI_DIR", pki.c_str(), 1) != 0 || setenv("DFCOV_IDENTITY", env.identity.c_str(), 1) != 0) {
      return "cannot set the secure DDS environment";
    }
  }
  // An explicit file (or the secure one) replaces the caller's CYCLONEDDS_URI: a plain one would
  // leave a secure launch unprotected without saying so.
  if (!config.empty())
    return setenv("CYCLONEDDS_URI", uri_of(config).c_str(), 1) == 0 ? "" : "cannot set CYCLONEDDS_URI";
  if (std::getenv("CYCLONEDDS_URI") == nullptr &&
      setenv("CYCLONEDDS_URI", uri_of(env.loopback_config).c_str(), 1) != 0) {
    return "cannot set CYCLONEDDS_URI";
  }
  return {};
}

}  // namespace dfcov::launcher
