// Data model of a launch file, as read (before ${var} expansion and path resolution).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pf::launch {

// Every string that may contain ${var} keeps the key path it came from, so an
// unknown variable can be reported as e.g. "processes[2].args[1]".
struct SourcedString {
  std::string text;
  std::string key_path;
  int line = 0;  // 1-based line in the launch file; 0 when unknown
};

struct ProcessSpec {
  std::string name;
  SourcedString exec;
  std::vector<SourcedString> args;
  std::optional<SourcedString> config;
  bool required = false;
  bool respawn = false;
  int respawn_max = 3;
  std::vector<std::pair<std::string, SourcedString>> env;  // declared order is kept
  double stop_timeout_s = 5.0;
  bool pass_common = true;
  std::optional<SourcedString> host;  // `host:`, a name of network.hosts
};

// The process an `arm:` key adds, and what it runs (resolved like a bare exec name).
inline constexpr const char* kArmProcessName = "arm";
inline constexpr const char* kArmExec = "pf-vehicle-ctl";

// `arm:` — after the declared processes, one more: pf-vehicle-ctl arm --wait-ready timeout_s.
struct ArmSpec {
  std::string when = "ready";  // the only value so far: as soon as the vehicle says it is armable
  double timeout_s = 30.0;
  int line = 0;  // of the `arm` key, for errors about the process it becomes
  std::optional<SourcedString> host;
};

// `network:` — where the processes run and how their participants find each other. With hosts,
// every process names one, and pf-launch --host NAME starts that host's share only. On the lab
// network each started process gets PF_DDS_NETWORK=lab, PF_DDS_ADDRESS (its host's address),
// PF_DDS_DISCOVERY_SERVERS and PF_DDS_PEERS (every host's address) (dds/network_setup.hpp).
struct NetworkSpec {
  std::string kind = "loopback";  // or "lab"; may come from a ${var}
  SourcedString kind_source;
  std::vector<SourcedString> discovery;                      // ADDRESS:PORT, server id = index
  std::vector<std::pair<std::string, SourcedString>> hosts;  // name -> address, declared order
  int line = 0;

  // "mocap, ground, vehicle": for the messages that name the hosts.
  std::string host_names() const {
    std::string out;
    for (const auto& [name, address] : hosts) out += (out.empty() ? "" : ", ") + name;
    return out;
  }
};

struct LaunchSpec {
  std::string file;       // path of the launch file as given
  std::string directory;  // absolute directory containing the launch file
  std::string name;
  int domain = 0;
  std::optional<long long> vehicle;
  std::map<std::string, std::string> vars;
  std::vector<ProcessSpec> processes;
  std::optional<ArmSpec> arm;
  std::optional<NetworkSpec> network;
};

}  // namespace pf::launch
