// pf-launch: starts the processes declared in a YAML launch file and supervises them.
#include <signal.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "launch_error.hpp"
#include "launch_file_format.hpp"
#include "launch_file_parser.hpp"
#include "resolved_process.hpp"
#include "summary_writer.hpp"
#include "supervisor.hpp"

namespace fs = std::filesystem;
using namespace pf::launch;

namespace {

constexpr int kExitRefused = 2;
constexpr int kExitFailed = 1;

std::string launcher_directory() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path().string() : self.parent_path().string();
}

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y%m%d-%H%M%S", &local);
  return buffer;
}

// Two launches in the same second must not share (and interleave) one run directory.
fs::path default_run_dir(const std::string& launch_name) {
  const fs::path base = fs::absolute(fs::path("runs") / (launch_name + "-" + timestamp()));
  fs::path candidate = base;
  for (int n = 2; fs::exists(candidate); ++n) candidate = base.string() + "-" + std::to_string(n);
  return candidate;
}

std::shared_ptr<spdlog::logger> make_logger(const std::string& launch_log_path) {
  auto to_stdout = std::make_shared<spdlog::sinks::stdout_sink_mt>();
  auto to_file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(launch_log_path, false);
  auto logger = std::make_shared<spdlog::logger>("pf-launch", spdlog::sinks_init_list{to_stdout, to_file});
  logger->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [pf-launch] [%l] %v");
  logger->set_level(spdlog::level::info);
  logger->flush_on(spdlog::level::info);  // launch.log must be complete even if we are killed
  return logger;
}

void print_dry_run(const std::vector<ResolvedProcess>& processes, const fs::path& run_dir) {
  std::cout << "run directory: " << run_dir.string() << " (not created: --dry-run)\n";
  for (const auto& process : processes) {
    std::vector<std::string> line;
    line.push_back("PF_RUN_DIR=" + run_dir.string());
    for (const auto& [key, value] : process.env) line.push_back(key + "=" + value);
    for (const auto& arg : process.argv) line.push_back(arg);
    std::cout << process.name << ": " << shell_command_line(line) << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "pf-launch: start the processes declared in a YAML launch file, supervise them, stop them in reverse "
      "order"};
  app.footer(kLaunchFileFormat);
  std::string launch_file;
  std::string run_dir_option;
  std::optional<int> domain;
  std::vector<std::string> var_options;
  std::string root_option;
  bool dry_run = false;
  app.add_option("launch_file", launch_file, "YAML launch file")->required();
  app.add_option("--run-dir", run_dir_option,
                 "where logs and summary.json go (default: runs/<name>-<YYYYmmdd-HHMMSS>)");
  app.add_option("--domain", domain, "DDS domain for every process, overrides the file's 'domain'")
      ->check(CLI::Range(0, 232));
  app.add_option("--var", var_options, "KEY=VALUE for ${KEY}; repeatable; overrides the file's 'vars'")
      ->allow_extra_args(false);
  app.add_option("--root", root_option,
                 "second directory for relative config/exec paths (default: current directory)");
  app.add_flag("--dry-run", dry_run, "print the resolved command lines and exit");
  std::string host_option;
  app.add_option("--host", host_option,
                 "start only the processes the file's network.hosts places on this host");
  std::vector<std::string> omit;
  app.add_option("--omit", omit,
                 "do not start this declared process (repeatable): e.g. --omit logger to fly without the "
                 "recorder (the square launch files say which --var goes with it)")
      ->allow_extra_args(false);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::ParseError& error) {
    app.exit(error);
    return kExitRefused;
  }

  ResolveOptions options;
  options.domain_override = domain;
  for (const auto& entry : var_options) {
    const auto equals = entry.find('=');
    if (equals == std::string::npos || equals == 0) {
      std::cerr << "pf-launch: --var '" << entry << "': expected KEY=VALUE\n";
      return kExitRefused;
    }
    options.var_overrides[entry.substr(0, equals)] = entry.substr(equals + 1);
  }
  options.root_dir = fs::absolute(root_option.empty() ? fs::current_path() : fs::path(root_option))
                         .lexically_normal()
                         .string();
  options.launcher_dir = launcher_directory();
  if (!host_option.empty()) options.host = host_option;
  options.omit = omit;

  LaunchSpec spec;
  std::vector<ResolvedProcess> processes;
  try {
    spec = parse_launch_file(launch_file);
    processes = resolve_processes(spec, options);
  } catch (const LaunchFileError& error) {
    std::cerr << "pf-launch: " << error.what() << "\n";
    return kExitRefused;
  }

  const fs::path run_dir =
      run_dir_option.empty() ? default_run_dir(spec.name) : fs::absolute(run_dir_option).lexically_normal();
  if (dry_run) {
    print_dry_run(processes, run_dir);
    return 0;
  }

  // Blocked before anything starts so a Ctrl-C during start-up is still handled as a stop request.
  block_supervisor_signals();

  std::error_code ec;
  fs::create_directories(run_dir, ec);
  if (ec) {
    std::cerr << "pf-launch: cannot create run directory " << run_dir.string() << ": " << ec.message()
              << "\n";
    return kExitFailed;
  }

  std::shared_ptr<spdlog::logger> log;
  try {
    log = make_logger((run_dir / "launch.log").string());
  } catch (const spdlog::spdlog_ex& error) {
    std::cerr << "pf-launch: cannot open " << (run_dir / "launch.log").string() << ": " << error.what()
              << "\n";
    return kExitFailed;
  }
  log->info("launch '{}' from {} (pid {}){}, run directory {}", spec.name, spec.file, ::getpid(),
            options.host ? ", host " + *options.host : std::string(), run_dir.string());

  const SupervisorResult result = supervise(processes, run_dir.string(), *log);
  log->info("all processes ended: {}; exit status {}", result.stop_reason, result.exit_status);

  const SummaryContext context{spec.name, spec.file, run_dir.string()};
  const std::string summary_path = (run_dir / "summary.json").string();
  int exit_status = result.exit_status;
  try {
    write_summary(summary_path, context, result);
  } catch (const std::exception& error) {
    std::cerr << "pf-launch: " << error.what() << "\n";
    exit_status = kExitFailed;
  }
  for (const auto& failure : result.failures) std::cerr << "pf-launch: " << failure << "\n";
  return exit_status;
}
