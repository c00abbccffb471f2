#include "stack_harness.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pf::test {

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

CommandResult run(const std::string& command, const std::string& stderr_file) {
  const std::string full = command + (stderr_file.empty() ? "" : " 2>" + quote(stderr_file));
  CommandResult r;
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) throw std::runtime_error("popen failed: " + command);
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

nlohmann::json last_json_line(const std::string& out) {
  const auto end = out.find_last_not_of('\n');
  if (end == std::string::npos) throw std::runtime_error("no output");
  const auto start = out.rfind('\n', end);
  return nlohmann::json::parse(out.substr(start == std::string::npos ? 0 : start + 1,
                                          end + 1 - (start == std::string::npos ? 0 : start + 1)));
}

CommandResult launch(const std::string& launch_file, const std::filesystem::path& run_dir, int domain,
                     const std::vector<std::string>& vars) {
  std::string cmd = quote(bin("pf-launch")) + " " + quote(launch_file) + " --root " + quote(source_root()) +
                    " --run-dir " + quote(run_dir.string()) + " --domain " + std::to_string(domain);
  for (const auto& v : vars) cmd += " --var " + quote(v);
  const auto err = run_dir.parent_path() / (run_dir.filename().string() + ".launch.err");
  remove_when_passed(err);  // beside the run: outside any fresh_dir when the run is one
  return run(cmd, err.string());
}

}  // namespace pf::test
