#pragma once
// Runs the project's programs for multi-process tests.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_files.hpp"

namespace pf::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
};

// Runs through /bin/sh; stderr goes to `stderr_file` if given (kept for failure messages).
CommandResult run(const std::string& command, const std::string& stderr_file = "");
std::string quote(const std::string& s);
// The JSON object on the last line of `out`.
nlohmann::json last_json_line(const std::string& out);

// pf-launch FILE --run-dir DIR --domain D --root SRC [--var k=v...]; returns its result.
CommandResult launch(const std::string& launch_file, const std::filesystem::path& run_dir, int domain,
                     const std::vector<std::string>& vars = {});

}  // namespace pf::test
