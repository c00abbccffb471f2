#include "resolved_process.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "launch_error.hpp"
#include "substitution.hpp"

namespace pf::launch {
namespace {

namespace fs = std::filesystem;

bool is_executable_file(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && ::access(path.c_str(), X_OK) == 0;
}

std::string normalized(const fs::path& path) { return path.lexically_normal().string(); }

std::string resolve_exec(const std::string& exec, const LaunchSpec& spec, const ResolveOptions& options,
                         const SourcedString& source) {
  std::vector<fs::path> candidates;
  std::string looked_in;
  if (exec.find('/') != std::string::npos) {
    const fs::path path(exec);
    if (path.is_absolute()) {
      candidates.push_back(path);
      looked_in = "that absolute path";
    } else {
      candidates.push_back(fs::path(spec.directory) / path);
      candidates.push_back(fs::path(options.root_dir) / path);
      looked_in = spec.directory + " and " + options.root_dir;
    }
  } else {
    // The launcher's own directory wins over PATH so a build tree never picks up an installed copy.
    candidates.push_back(fs::path(options.launcher_dir) / exec);
    looked_in = options.launcher_dir + " and PATH";
    if (const char* path_env = std::getenv("PATH")) {
      std::string entries = path_env;
      std::size_t start = 0;
      while (start <= entries.size()) {
        const std::size_t end = entries.find(':', start);
        std::string dir = entries.substr(start, end == std::string::npos ? std::string::npos : end - start);
        if (dir.empty()) dir = ".";
        candidates.push_back(fs::path(dir) / exec);
        if (end == std::string::npos) break;
        start = end + 1;
      }
    }
  }
  for (const auto& candidate : candidates) {
    if (is_executable_file(candidate)) {
      std::error_code ec;
      const fs::path absolute = fs::absolute(candidate, ec);
      return normalized(ec ? candidate : absolute);
    }
  }
  throw LaunchFileError(spec.file, source.line, source.key_path,
                        "cannot find executable '" + exec + "' (looked in " + looked_in + ")");
}

std::string resolve_config(const std::string& config, const LaunchSpec& spec, const ResolveOptions& options,
                           const SourcedString& source) {
  const fs::path path(config);
  std::vector<fs::path> candidates;
  if (path.is_absolute()) {
    candidates.push_back(path);
  } else {
    candidates.push_back(fs::path(spec.directory) / path);
    candidates.push_back(fs::path(options.root_dir) / path);
  }
  for (const auto& candidate : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return normalized(candidate);
  }
  std::string looked;
  for (const auto& candidate : candidates) looked += (looked.empty() ? "" : ", ") + normalized(candidate);
  throw LaunchFileError(spec.file, source.line, source.key_path,
                        "config file not found (looked for " + looked + ")");
}

void append_common(std::vector<std::string>& argv, const LaunchSpec& spec, int domain) {
  argv.push_back("--domain");
  argv.push_back(std::to_string(domain));
  if (spec.vehicle) {
    argv.push_back("--vehicle");
    argv.push_back(std::to_string(*spec.vehicle));
  }
}

std::string seconds_arg(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

ResolvedProcess arm_process(const ArmSpec& arm, const LaunchSpec& spec, const ResolveOptions& options,
                            int domain) {
  ResolvedProcess out;
  out.name = kArmProcessName;
  out.role = ProcessRole::Arm;
  const SourcedString exec{kArmExec, "arm", arm.line};
  out.exec_path = resolve_exec(exec.text, spec, options, exec);
  // The ARM itself gets pf-vehicle-ctl's default --timeout: once armable, the vehicle answers at once.
  out.argv = {out.exec_path, "arm", "--wait-ready", seconds_arg(arm.timeout_s), "--sender", "pf-launch"};
  append_common(out.argv, spec, domain);
  return out;
}

// What `network:` and --host give every process started here.
std::vector<std::pair<std::string, std::string>> network_environment(
    const LaunchSpec& spec, const ResolveOptions& options, const std::map<std::string, std::string>& vars) {
  if (!spec.network) {
    if (options.host)
      throw LaunchFileError(spec.file, 0, "", "--host " + *options.host + ": the file has no network.hosts");
    return {};
  }
  const NetworkSpec& network = *spec.network;
  const SourcedString* address = nullptr;
  if (!network.hosts.empty()) {
    if (!options.host) {
      throw LaunchFileError(
          spec.file, network.line, "network.hosts",
          "places processes on hosts " + network.host_names() + ": start each with --host NAME");
    }
    for (const auto& [name, a] : network.hosts) {
      if (name == *options.host) address = &a;
    }
    if (address == nullptr) {
      throw LaunchFileError(spec.file, network.line, "network.hosts",
                            "--host " + *options.host + " is not one of " + network.host_names());
    }
  } else if (options.host) {
    throw LaunchFileError(spec.file, network.line, "network",
                          "--host " + *options.host + ": the file has no network.hosts");
  }
  const std::string kind = expand_vars(network.kind_source, vars, spec.file);
  if (kind == "loopback") return {};
  if (kind != "lab") {
    throw LaunchFileError(spec.file, network.kind_source.line, network.kind_source.key_path,
                          "'" + kind + "': expected loopback or lab");
  }
  if (address == nullptr) {
    throw LaunchFileError(spec.file, network.line, "network.hosts",
                          "the lab network needs the address of each host (network.hosts: NAME: ADDRESS)");
  }
  if (network.discovery.empty()) {
    throw LaunchFileError(spec.file, network.line, "network.discovery",
                          "the lab network needs its discovery servers (a list of ADDRESS:PORT)");
  }
  std::string servers;
  for (const auto& d : network.discovery)
    servers += (servers.empty() ? "" : ",") + expand_vars(d, vars, spec.file);
  // Every host, for discovery without a server (DDS-Security on Fast DDS 2.9: network_setup.hpp).
  std::string peers;
  for (const auto& [name, host_address] : network.hosts) {
    const std::string a = expand_vars(host_address, vars, spec.file);
    if (("," + peers + ",").find("," + a + ",") == std::string::npos) peers += (peers.empty() ? "" : ",") + a;
  }
  return {{"PF_DDS_NETWORK", "lab"},
          {"PF_DDS_ADDRESS", expand_vars(*address, vars, spec.file)},
          {"PF_DDS_DISCOVERY_SERVERS", servers},
          {"PF_DDS_PEERS", peers}};
}

}  // namespace

std::vector<ResolvedProcess> resolve_processes(const LaunchSpec& spec, const ResolveOptions& options) {
  std::map<std::string, std::string> vars = spec.vars;
  for (const auto& [key, value] : options.var_overrides) vars[key] = value;
  const int domain = options.domain_override.value_or(spec.domain);

  const std::vector<std::pair<std::string, std::string>> network_env =
      network_environment(spec, options, vars);
  const bool placed = spec.network && !spec.network->hosts.empty();
  const auto here = [&](const std::optional<SourcedString>& host) {
    return !placed || (host && host->text == *options.host);
  };

  for (const std::string& name : options.omit) {
    std::string names;
    bool declared = false;
    for (const ProcessSpec& process : spec.processes) {
      declared = declared || process.name == name;
      names += (names.empty() ? "" : ", ") + process.name;
    }
    if (!declared)
      throw LaunchFileError(spec.file, 0, "", "--omit " + name + ": no process of that name (" + names + ")");
  }
  const auto omitted = [&](const std::string& name) {
    return std::find(options.omit.begin(), options.omit.end(), name) != options.omit.end();
  };

  std::vector<ResolvedProcess> resolved;
  for (const ProcessSpec& process : spec.processes) {
    if (!here(process.host) || omitted(process.name)) continue;
    ResolvedProcess out;
    out.env = network_env;
    out.name = process.name;
    out.required = process.required;
    out.respawn = process.respawn;
    out.respawn_max = process.respawn_max;
    out.stop_timeout_s = process.stop_timeout_s;

    const std::string exec = expand_vars(process.exec, vars, spec.file);
    out.exec_path = resolve_exec(exec, spec, options, process.exec);
    out.argv.push_back(out.exec_path);
    for (const auto& arg : process.args) out.argv.push_back(expand_vars(arg, vars, spec.file));
    // Common arguments go last: a leading "--domain" would be taken as an option by
    // wrappers such as "sh -c SCRIPT", while trailing ones are harmless extras.
    if (process.config) {
      const std::string config = expand_vars(*process.config, vars, spec.file);
      out.argv.push_back("--config");
      out.argv.push_back(resolve_config(config, spec, options, *process.config));
    }
    if (process.pass_common) append_common(out.argv, spec, domain);
    for (const auto& [key, value] : process.env)
      out.env.emplace_back(key, expand_vars(value, vars, spec.file));
    resolved.push_back(std::move(out));
  }
  if (spec.arm && here(spec.arm->host)) {
    resolved.push_back(arm_process(*spec.arm, spec, options, domain));
    resolved.back().env = network_env;
  }
  return resolved;
}

std::string shell_command_line(const std::vector<std::string>& argv) {
  std::string line;
  for (const auto& arg : argv) {
    if (!line.empty()) line += ' ';
    const bool plain = !arg.empty() && arg.find_first_not_of(
                                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                           "0123456789_-+=/.,:@%") == std::string::npos;
    if (plain) {
      line += arg;
      continue;
    }
    line += '\'';
    for (const char c : arg) {
      if (c == '\'')
        line += "'\\''";
      else
        line += c;
    }
    line += '\'';
  }
  return line;
}

}  // namespace pf::launch
