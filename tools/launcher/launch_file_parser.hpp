// Reads and validates a launch file; refuses anything malformed with a LaunchFileError.
#pragma once

#include <string>

#include "launch_spec.hpp"

namespace pf::launch {

// Throws LaunchFileError naming file, line, key path and reason. ${var} references are
// left unexpanded here: expansion needs the CLI overrides (see substitution.hpp).
LaunchSpec parse_launch_file(const std::string& path);

// Same as parse_launch_file but from text; `file_label` is used in messages and
// `directory` becomes LaunchSpec::directory.
LaunchSpec parse_launch_text(const std::string& text, const std::string& file_label,
                             const std::string& directory);

}  // namespace pf::launch
