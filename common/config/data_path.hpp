#pragma once
#include <filesystem>
#include <string>

namespace pf::config {

// Directory with the shipped data (profiles, missions, launch files): $PF_DATA_DIR if set, else the
// source tree this build came from.
std::filesystem::path data_dir();

// `name_or_path` is either an existing file, or a short name looked up as
// data_dir()/subdir/name.yaml (e.g. resolve_named_file("lab", "common/control/profiles")).
// Throws ConfigError listing where it looked.
std::filesystem::path resolve_named_file(const std::string& name_or_path, const std::string& subdir);

}  // namespace pf::config
