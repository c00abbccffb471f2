// Runs a set of resolved processes to completion: start in order, watch, respawn, stop in reverse.
#pragma once

#include <sys/types.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "resolved_process.hpp"

namespace spdlog {
class logger;
}

namespace pf::launch {

struct RunRecord {
  pid_t pid = 0;
  std::optional<int> exit_code;  // set when the process exited normally
  std::optional<int> signal;     // set when a signal ended it
  bool stopped_by_launcher = false;
  bool killed_after_timeout = false;
  // From the kernel at the exit (wait4): CPU time of the process and its threads, peak RSS.
  double cpu_user_s = 0.0;
  double cpu_system_s = 0.0;
  long max_rss_kib = 0;
};

struct ProcessOutcome {
  std::string name;
  bool required = false;
  std::string log_path;
  std::vector<RunRecord> runs;  // one per start, in order
  bool failed = false;
  std::string failure;  // human-readable, empty unless failed
};

struct SupervisorResult {
  std::vector<ProcessOutcome> processes;  // declared order
  std::vector<std::string> failures;      // one line per failure, in the order they happened
  std::string stop_reason;
  int exit_status = 0;
};

// Expects SIGINT, SIGTERM and SIGCHLD to be blocked in the calling thread (see
// block_supervisor_signals) so that none is lost between starting and waiting.
SupervisorResult supervise(const std::vector<ResolvedProcess>& processes, const std::string& run_dir,
                           spdlog::logger& log);

void block_supervisor_signals();

}  // namespace pf::launch
