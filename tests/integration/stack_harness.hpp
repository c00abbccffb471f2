#pragma once
// Runs the project's programs for multi-process tests.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pf::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
};

std::string bin(const std::string& name);      // build/bin/NAME
std::string source(const std::string& path);   // repository path
std::filesystem::path fresh_dir(const std::string& name);  // empty temp dir for this test
// Runs through /bin/sh; stderr goes to `stderr_file` if given (kept for failure messages).
CommandResult run(const std::string& command, const std::string& stderr_file = "");
std::string quote(const std::string& s);
std::string read_file(const std::filesystem::path& p);
void write_file(const std::filesystem::path& p, const std::string& text);
// The JSON object on the last line of `out`.
nlohmann::json last_json_line(const std::string& out);

// pf-launch FILE --run-dir DIR --domain D --root SRC [--var k=v...]; returns its result.
CommandResult launch(const std::string& launch_file, const std::filesystem::path& run_dir, int domain,
                     const std::vector<std::string>& vars = {});

}  // namespace pf::test
