#pragma once
// Which Cyclone configuration dflaunch joins with, set in its environment before the link
// starts (Cyclone reads CYCLONEDDS_URI): as dfmonitor chooses. --secure: the secure template
// (config/cyclonedds-secure.xml unless --config names another) with the PKI folder and the
// identity, "launcher" by default (docs/security.md); else --config; else the caller's
// CYCLONEDDS_URI; else the loopback file.
#include <string>

namespace dfcov::launcher {

struct DdsEnvironment {
  std::string config_path;  // --config, or empty
  std::string pki_dir;      // --secure, or empty
  std::string identity = "launcher";
  std::string loopback_config;  // the build's config/cyclonedds-loopback.xml
  std::string secure_config;    // the build's config/cyclonedds-secure.xml
};

// Why the environment cannot be set (a missing PKI file, named), or empty. Sets CYCLONEDDS_URI,
// and with --secure DFCOV_PKI_DIR (absolute) and DFCOV_IDENTITY.
std::string enter_dds_environment(const DdsEnvironment& env);

}  // namespace dfcov::launcher
