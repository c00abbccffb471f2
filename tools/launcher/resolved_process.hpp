// A process ready to start: absolute executable, full argv, extra environment.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "launch_spec.hpp"

namespace pf::launch {

// Declared: a process of the file's `processes:`. Arm: the one `arm:` adds; the supervisor
// reports how it ended as the arming's outcome.
enum class ProcessRole { Declared, Arm };

struct ResolvedProcess {
  std::string name;
  ProcessRole role = ProcessRole::Declared;
  std::string exec_path;                                 // absolute
  std::vector<std::string> argv;                         // argv[0] == exec_path
  std::vector<std::pair<std::string, std::string>> env;  // added on top of the launcher's environment
  bool required = false;
  bool respawn = false;
  int respawn_max = 3;
  double stop_timeout_s = 5.0;
};

struct ResolveOptions {
  std::optional<int> domain_override;
  std::map<std::string, std::string> var_overrides;
  std::string root_dir;             // absolute; second place to look for relative config/exec paths
  std::string launcher_dir;         // absolute; where sibling pf-* executables live
  std::optional<std::string> host;  // --host: start only this host's processes (network.hosts)
  std::vector<std::string> omit;    // --omit: declared processes not to start
};

// Expands ${var}, resolves exec and config paths and appends the common arguments. With `arm:`,
// the arm process comes last: pf-vehicle-ctl arm --wait-ready TIMEOUT --sender pf-launch, with the
// common arguments, not required.
// Throws LaunchFileError for unknown variables, executables or config files that cannot be found,
// and for an --omit name that no declared process has.
std::vector<ResolvedProcess> resolve_processes(const LaunchSpec& spec, const ResolveOptions& options);

// argv rendered so it can be pasted into a POSIX shell.
std::string shell_command_line(const std::vector<std::string>& argv);

}  // namespace pf::launch
