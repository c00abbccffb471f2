#include "gnuplot_process.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace pf::plot {
namespace {

// gnuplot echoes the failing command and a caret line before the message proper
// ("file" line N: reason); prefer that line, else the first non-blank one.
std::string first_error_line(const std::filesystem::path& log_file) {
  std::ifstream in(log_file);
  std::string line;
  std::string first_non_blank;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t^") == std::string::npos) continue;
    if (line.find(" line ") != std::string::npos && line.find(':') != std::string::npos) {
      return line;
    }
    if (first_non_blank.empty()) first_non_blank = line;
  }
  return first_non_blank.empty() ? "no error output" : first_non_blank;
}

}  // namespace

std::optional<std::filesystem::path> find_gnuplot() {
  const char* path_env = std::getenv("PATH");
  if (path_env == nullptr) return std::nullopt;
  std::string_view remaining(path_env);
  while (true) {
    const std::size_t colon = remaining.find(':');
    std::string_view dir = remaining.substr(0, colon);
    // An empty PATH entry means the current directory (POSIX).
    const std::filesystem::path candidate =
        std::filesystem::path(dir.empty() ? "." : std::string(dir)) / "gnuplot";
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec) &&
        ::access(candidate.c_str(), X_OK) == 0) {
      return std::filesystem::absolute(candidate, ec);
    }
    if (colon == std::string_view::npos) return std::nullopt;
    remaining.remove_prefix(colon + 1);
  }
}

void run_gnuplot_script(const std::filesystem::path& gnuplot,
                        const std::filesystem::path& script,
                        const std::filesystem::path& log_file) {
  // Everything the child needs is prepared before fork: after fork only async-signal-safe
  // calls are allowed (the parent may be multithreaded).
  const std::string gnuplot_path = gnuplot.string();
  const std::string work_dir = script.parent_path().empty() ? "." : script.parent_path().string();
  const std::string script_name = script.filename().string();
  const std::string log_path = std::filesystem::absolute(log_file).string();
  static constexpr char kExecFailed[] = "pf_plot: could not execute gnuplot\n";
  char* const argv[] = {const_cast<char*>(gnuplot_path.c_str()),
                        const_cast<char*>(script_name.c_str()), nullptr};

  const pid_t pid = ::fork();
  if (pid < 0) {
    throw std::runtime_error(std::string("cannot start gnuplot: fork failed: ") +
                             std::strerror(errno));
  }
  if (pid == 0) {
    const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (log_fd < 0 || null_fd < 0) ::_exit(126);
    // stdin from /dev/null: a stray `pause` in a user-edited script must not hang us.
    ::dup2(null_fd, STDIN_FILENO);
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    if (::chdir(work_dir.c_str()) != 0) ::_exit(126);
    ::execv(gnuplot_path.c_str(), argv);
    [[maybe_unused]] const auto ignored = ::write(STDERR_FILENO, kExecFailed, sizeof kExecFailed - 1);
    ::_exit(127);
  }

  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      throw std::runtime_error(std::string("lost track of gnuplot: waitpid failed: ") +
                               std::strerror(errno));
    }
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;

  const std::string how = WIFEXITED(status)
                              ? "exit code " + std::to_string(WEXITSTATUS(status))
                              : "signal " + std::to_string(WTERMSIG(status));
  std::string reason = first_error_line(log_file);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 126 && reason == "no error output") {
    reason = "cannot open log file, /dev/null or directory '" + work_dir + "'";
  }
  throw std::runtime_error("gnuplot failed on '" + script.string() + "' (" + how +
                           "): " + reason);
}

}  // namespace pf::plot
