#include <cstdlib>
#include <string>
#include <vector>

#include "dds/app.hpp"

namespace pf::dds {

void add_common_options(CLI::App& app, CommonOptions& options) {
  app.add_option("--config", options.config_path, "configuration file")->type_name("FILE");
  // 232 is the highest domain whose RTPS port numbers still fit in 16 bits.
  app.add_option("--domain", options.domain, "DDS domain id")
      ->check(CLI::Range(0u, 232u))
      ->capture_default_str();
  app.add_option("--vehicle", options.vehicle, "vehicle id (the DDS key)")
      ->type_name("ID")
      ->capture_default_str();
  app.add_option("--log-level", options.log_level, "log level")
      ->check(CLI::IsMember(std::vector<std::string>{"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();
  add_security_options(app);
}

void add_security_options(CLI::App& app) {
  // Every participant of the process reads them (security_setup.hpp), so they travel as variables.
  app.add_option_function<std::string>(
         "--security", [](const std::string& dir) { ::setenv("PF_DDS_SECURITY", dir.c_str(), 1); },
         "DDS-Security directory from tools/security init (same as PF_DDS_SECURITY=DIR)")
      ->type_name("DIR")
      ->check(CLI::ExistingDirectory);
  app.add_option_function<std::string>(
         "--identity", [](const std::string& name) { ::setenv("PF_DDS_IDENTITY", name.c_str(), 1); },
         "with --security: the identity of DIR/identities/ to use (same as PF_DDS_IDENTITY; default: the "
         "program's own, e.g. pf-topic)")
      ->type_name("NAME");
}

}  // namespace pf::dds
