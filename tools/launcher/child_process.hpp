// Starting one child: fork/exec with its output appended to a log file.
#pragma once

#include <sys/types.h>

#include <string>
#include <utility>
#include <vector>

namespace pf::launch {

struct SpawnRequest {
  std::string exec_path;
  std::vector<std::string> argv;
  std::vector<std::pair<std::string, std::string>>
      extra_env;         // overrides inherited variables of the same name
  std::string log_path;  // stdout and stderr are appended here
};

// Returns the child's PID. Throws std::runtime_error (with the errno text) when the log
// cannot be opened or exec fails. The child gets stdin from /dev/null, default signal
// dispositions, an empty signal mask, and SIGTERM if the launcher dies without stopping it.
pid_t spawn_child(const SpawnRequest& request);

// "SIGTERM" for 15; "signal N" when the number has no name.
std::string signal_name(int signal_number);

}  // namespace pf::launch
