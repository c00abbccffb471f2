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
}

}  // namespace pf::dds
