#include "launcher_harness.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace pf::launch::test {
namespace {

constexpr std::chrono::milliseconds kPollInterval{10};

// A launcher that exits while we poll is reaped here so its status is not lost.
struct ReapedStatus {
  pid_t pid = 0;
  int status = 0;
};
ReapedStatus g_reaped;

bool try_reap(pid_t pid) {
  if (g_reaped.pid == pid) return true;
  int status = 0;
  const pid_t got = ::waitpid(pid, &status, WNOHANG);
  if (got == pid) {
    g_reaped = {pid, status};
    return true;
  }
  return false;
}

}  // namespace

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "pf_launch_test_XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> read_lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

pid_t start_launcher(const std::vector<std::string>& args, const std::filesystem::path& capture_dir) {
  std::vector<std::string> argv_strings{PF_LAUNCH_BINARY};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);

  const std::string out_path = (capture_dir / "launcher.stdout").string();
  const std::string err_path = (capture_dir / "launcher.stderr").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error(std::string("posix_spawn pf-launch failed: ") + std::strerror(rc));
  return pid;
}

LauncherRun wait_launcher(pid_t pid, const std::filesystem::path& capture_dir) {
  const auto deadline = std::chrono::steady_clock::now() + kGuardTimeout;
  while (!try_reap(pid)) {
    if (std::chrono::steady_clock::now() > deadline) {
      ADD_FAILURE() << "pf-launch pid " << pid << " still running after the guard timeout; killing it";
      ::kill(pid, SIGKILL);
      int status = 0;
      ::waitpid(pid, &status, 0);
      g_reaped = {pid, status};
      break;
    }
    std::this_thread::sleep_for(kPollInterval);
  }
  LauncherRun run;
  run.exit_status = WIFEXITED(g_reaped.status) ? WEXITSTATUS(g_reaped.status) : -1;
  g_reaped = {};
  run.out = read_file(capture_dir / "launcher.stdout");
  run.err = read_file(capture_dir / "launcher.stderr");
  return run;
}

LauncherRun run_launcher(const std::vector<std::string>& args, const std::filesystem::path& capture_dir) {
  return wait_launcher(start_launcher(args, capture_dir), capture_dir);
}

bool wait_for_file(const std::filesystem::path& path, pid_t launcher) {
  const auto deadline = std::chrono::steady_clock::now() + kGuardTimeout;
  while (!std::filesystem::exists(path)) {
    if (try_reap(launcher)) {
      ADD_FAILURE() << "pf-launch exited before " << path << " appeared";
      return false;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ADD_FAILURE() << path << " did not appear within the guard timeout";
      return false;
    }
    std::this_thread::sleep_for(kPollInterval);
  }
  return true;
}

bool process_exists(pid_t pid) { return ::kill(pid, 0) == 0 || errno == EPERM; }

}  // namespace pf::launch::test
