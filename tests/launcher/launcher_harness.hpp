// Runs the real pf-launch binary as a child process for black-box tests.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pf::launch::test {

// Only a guard against a hung launcher: tests never assert how long anything took.
inline constexpr std::chrono::seconds kGuardTimeout{60};

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

struct LauncherRun {
  int exit_status = -1;  // -1 if it did not exit normally
  std::string out;
  std::string err;
};

void write_file(const std::filesystem::path& path, const std::string& text);
std::string read_file(const std::filesystem::path& path);
std::vector<std::string> read_lines(const std::filesystem::path& path);

// Starts pf-launch with `args`, stdout/stderr captured into files under `capture_dir`.
pid_t start_launcher(const std::vector<std::string>& args, const std::filesystem::path& capture_dir);

// Waits for the launcher to exit; on guard timeout it SIGKILLs it and reports a test failure.
LauncherRun wait_launcher(pid_t pid, const std::filesystem::path& capture_dir);

LauncherRun run_launcher(const std::vector<std::string>& args, const std::filesystem::path& capture_dir);

// True once `path` exists; false (with a test failure) after the guard timeout or if
// `launcher` exits first (then waiting longer cannot help).
bool wait_for_file(const std::filesystem::path& path, pid_t launcher);

bool process_exists(pid_t pid);

}  // namespace pf::launch::test
