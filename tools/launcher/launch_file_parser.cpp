#include "launch_file_parser.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "launch_error.hpp"

namespace pf::launch {
namespace {

constexpr int kMaxDomainId = 232;  // highest domain id for which RTPS port mapping stays valid

// Keys are checked against fixed lists so a typo ("respwan") is refused instead of silently ignored.
const std::vector<std::string> kTopLevelKeys = {"name",      "domain", "vehicle", "vars",
                                                "processes", "arm",    "network"};
const std::vector<std::string> kArmKeys = {"when", "timeout_s", "host"};
const std::vector<std::string> kNetworkKeys = {"kind", "discovery", "hosts"};
const std::vector<std::string> kProcessKeys = {"name",           "exec",        "args",        "config",
                                               "required",       "respawn",     "respawn_max", "env",
                                               "stop_timeout_s", "pass_common", "realtime",    "host"};
const std::vector<std::string> kRealtimeKeys = {"fifo_priority", "lock_memory"};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& reason) const {
    throw LaunchFileError(file_, line_of(node), path, reason);
  }

  static int line_of(const YAML::Node& node) {
    if (!node.IsDefined()) return 0;
    const YAML::Mark mark = node.Mark();
    return mark.line >= 0 ? mark.line + 1 : 0;
  }

  static std::string describe(const YAML::Node& node) {
    switch (node.Type()) {
      case YAML::NodeType::Null:
        return "nothing (null)";
      case YAML::NodeType::Sequence:
        return "a list";
      case YAML::NodeType::Map:
        return "a mapping";
      case YAML::NodeType::Scalar:
        return "'" + node.Scalar() + "'";
      default:
        return "an undefined value";
    }
  }

  void expect_map(const YAML::Node& node, const std::string& path) const {
    if (!node.IsMap()) fail(node, path, "expected a mapping, got " + describe(node));
  }

  // Returns the map's entries after refusing unknown or repeated keys.
  std::vector<std::pair<std::string, YAML::Node>> entries(const YAML::Node& node, const std::string& path,
                                                          const std::vector<std::string>* allowed) const {
    expect_map(node, path);
    std::vector<std::pair<std::string, YAML::Node>> out;
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) fail(key, path, "keys must be plain strings, got " + describe(key));
      const std::string name = key.Scalar();
      const std::string child_path = path.empty() ? name : path + "." + name;
      if (!seen.insert(name).second) fail(key, child_path, "key appears more than once");
      if (allowed != nullptr && std::find(allowed->begin(), allowed->end(), name) == allowed->end()) {
        std::string known;
        for (const auto& k : *allowed) known += (known.empty() ? "" : ", ") + k;
        fail(key, child_path, "unknown key '" + name + "' (known keys: " + known + ")");
      }
      out.emplace_back(name, it->second);
    }
    return out;
  }

  std::string string_value(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "expected a string, got " + describe(node));
    return node.Scalar();
  }

  SourcedString sourced(const YAML::Node& node, const std::string& path) const {
    return SourcedString{string_value(node, path), path, line_of(node)};
  }

  bool bool_value(const YAML::Node& node, const std::string& path) const {
    bool value = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value))
      fail(node, path, "expected true or false, got " + describe(node));
    return value;
  }

  long long int_value(const YAML::Node& node, const std::string& path, long long min, long long max) const {
    if (!node.IsScalar()) fail(node, path, "expected an integer, got " + describe(node));
    const std::string& text = node.Scalar();
    std::size_t used = 0;
    long long value = 0;
    try {
      value = std::stoll(text, &used, 10);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size()) fail(node, path, "expected an integer, got " + describe(node));
    if (value < min || value > max)
      fail(node, path,
           "must be between " + std::to_string(min) + " and " + std::to_string(max) + ", got " + text);
    return value;
  }

  double positive_seconds(const YAML::Node& node, const std::string& path) const {
    double value = 0.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value))
      fail(node, path, "expected a number of seconds, got " + describe(node));
    if (value <= 0.0 || value > 3600.0)
      fail(node, path, "must be > 0 and <= 3600 seconds, got " + node.Scalar());
    return value;
  }

 private:
  std::string file_;
};

bool valid_process_name(const std::string& name) {
  if (name.empty()) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

bool valid_launch_name(const std::string& name) {
  if (name.empty()) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok) return false;
  }
  return name != "." && name != "..";
}

ProcessSpec parse_process(const Reader& reader, const YAML::Node& node, const std::string& path) {
  ProcessSpec process;
  bool has_name = false;
  bool has_exec = false;
  for (const auto& [key, value] : reader.entries(node, path, &kProcessKeys)) {
    const std::string key_path = path + "." + key;
    if (key == "name") {
      process.name = reader.string_value(value, key_path);
      if (!valid_process_name(process.name))
        reader.fail(value, key_path,
                    "'" + process.name + "' is not a valid name (use only a-z, 0-9, '_' and '-')");
      has_name = true;
    } else if (key == "exec") {
      process.exec = reader.sourced(value, key_path);
      if (process.exec.text.empty()) reader.fail(value, key_path, "must not be empty");
      has_exec = true;
    } else if (key == "args") {
      if (!value.IsSequence())
        reader.fail(value, key_path, "expected a list of strings, got " + Reader::describe(value));
      for (std::size_t i = 0; i < value.size(); ++i)
        process.args.push_back(reader.sourced(value[i], key_path + "[" + std::to_string(i) + "]"));
    } else if (key == "config") {
      process.config = reader.sourced(value, key_path);
      if (process.config->text.empty()) reader.fail(value, key_path, "must not be empty");
    } else if (key == "required") {
      process.required = reader.bool_value(value, key_path);
    } else if (key == "respawn") {
      process.respawn = reader.bool_value(value, key_path);
    } else if (key == "respawn_max") {
      process.respawn_max = static_cast<int>(reader.int_value(value, key_path, 0, 1000));
    } else if (key == "env") {
      for (const auto& [env_key, env_value] : reader.entries(value, key_path, nullptr)) {
        const std::string env_path = key_path + "." + env_key;
        if (env_key.empty() || env_key.find('=') != std::string::npos)
          reader.fail(value, env_path, "environment variable names must be non-empty and contain no '='");
        process.env.emplace_back(env_key, reader.sourced(env_value, env_path));
      }
    } else if (key == "realtime") {
      // Passed on as environment (dds/realtime_scheduling.hpp): the process applies it itself,
      // before its DDS threads exist, and says so once if the system refuses.
      for (const auto& [rt_key, rt_value] : reader.entries(value, key_path, &kRealtimeKeys)) {
        const std::string rt_path = key_path + "." + rt_key;
        if (rt_key == "fifo_priority") {
          process.env.emplace_back(
              "PF_RT_FIFO_PRIORITY",
              SourcedString{std::to_string(reader.int_value(rt_value, rt_path, 1, 99)), rt_path});
        } else {
          process.env.emplace_back("PF_RT_LOCK_MEMORY",
                                   SourcedString{reader.bool_value(rt_value, rt_path) ? "1" : "0", rt_path});
        }
      }
    } else if (key == "stop_timeout_s") {
      process.stop_timeout_s = reader.positive_seconds(value, key_path);
    } else if (key == "pass_common") {
      process.pass_common = reader.bool_value(value, key_path);
    } else if (key == "host") {
      process.host = reader.sourced(value, key_path);
    }
  }
  if (!has_name) reader.fail(node, path + ".name", "missing required key");
  if (!has_exec) reader.fail(node, path + ".exec", "missing required key");
  return process;
}

ArmSpec parse_arm(const Reader& reader, const YAML::Node& node) {
  ArmSpec arm;
  arm.line = Reader::line_of(node);
  bool has_when = false;
  for (const auto& [key, value] : reader.entries(node, "arm", &kArmKeys)) {
    const std::string key_path = "arm." + key;
    if (key == "when") {
      arm.when = reader.string_value(value, key_path);
      if (arm.when != "ready")
        reader.fail(value, key_path,
                    "'" + arm.when +
                        "' is not supported (the only value is 'ready': arm once the vehicle is armable)");
      has_when = true;
    } else if (key == "timeout_s") {
      arm.timeout_s = reader.positive_seconds(value, key_path);
    } else if (key == "host") {
      arm.host = reader.sourced(value, key_path);
    }
  }
  // Required, so that a file says when it arms instead of relying on a default it cannot see.
  if (!has_when) reader.fail(node, "arm.when", "missing required key");
  return arm;
}

NetworkSpec parse_network(const Reader& reader, const YAML::Node& node) {
  NetworkSpec network;
  network.line = Reader::line_of(node);
  network.kind_source = SourcedString{"loopback", "network.kind", network.line};
  for (const auto& [key, value] : reader.entries(node, "network", &kNetworkKeys)) {
    const std::string key_path = "network." + key;
    if (key == "kind") {
      network.kind_source = reader.sourced(value, key_path);
    } else if (key == "discovery") {
      if (!value.IsSequence() || value.size() == 0)
        reader.fail(value, key_path,
                    "expected a non-empty list of ADDRESS:PORT, got " + Reader::describe(value));
      for (std::size_t i = 0; i < value.size(); ++i)
        network.discovery.push_back(reader.sourced(value[i], key_path + "[" + std::to_string(i) + "]"));
    } else if (key == "hosts") {
      for (const auto& [host, address] : reader.entries(value, key_path, nullptr)) {
        if (!valid_launch_name(host)) reader.fail(value, key_path + "." + host, "not a valid host name");
        network.hosts.emplace_back(host, reader.sourced(address, key_path + "." + host));
      }
    }
  }
  return network;
}

bool has_host(const NetworkSpec& network, const std::string& host) {
  for (const auto& [name, address] : network.hosts) {
    if (name == host) return true;
  }
  return false;
}

// With hosts declared, every process and the ARM say where they run, and only there.
void check_hosts(const Reader& reader, const YAML::Node& root, const LaunchSpec& spec) {
  const bool placed = spec.network && !spec.network->hosts.empty();
  for (std::size_t i = 0; i < spec.processes.size(); ++i) {
    const auto& p = spec.processes[i];
    const std::string path = "processes[" + std::to_string(i) + "]";
    if (placed && !p.host)
      reader.fail(
          root["processes"][i], path + ".host",
          "missing: network.hosts places every process on a host (" + spec.network->host_names() + ")");
    if (!placed && p.host)
      reader.fail(root["processes"][i]["host"], path + ".host",
                  "names a host, but there is no network.hosts");
    if (placed && !has_host(*spec.network, p.host->text))
      reader.fail(root["processes"][i]["host"], path + ".host",
                  "unknown host '" + p.host->text + "' (network.hosts: " + spec.network->host_names() + ")");
  }
  if (spec.arm) {
    if (placed && !spec.arm->host)
      reader.fail(
          root["arm"], "arm.host",
          "missing: network.hosts places every process on a host (" + spec.network->host_names() + ")");
    if (!placed && spec.arm->host)
      reader.fail(root["arm"]["host"], "arm.host", "names a host, but there is no network.hosts");
    if (placed && !has_host(*spec.network, spec.arm->host->text))
      reader.fail(
          root["arm"]["host"], "arm.host",
          "unknown host '" + spec.arm->host->text + "' (network.hosts: " + spec.network->host_names() + ")");
  }
}

LaunchSpec parse_root(const Reader& reader, const YAML::Node& root, const std::string& file_label) {
  LaunchSpec spec;
  if (!root.IsMap())
    reader.fail(root, "", "expected a mapping at the top level, got " + Reader::describe(root));
  bool has_processes = false;
  YAML::Node arm_node;
  std::map<std::string, std::size_t> first_index;
  for (const auto& [key, value] : reader.entries(root, "", &kTopLevelKeys)) {
    if (key == "name") {
      spec.name = reader.string_value(value, key);
      if (!valid_launch_name(spec.name))
        reader.fail(value, key,
                    "'" + spec.name + "' is not a valid name (use only letters, digits, '_', '-', '.')");
    } else if (key == "domain") {
      spec.domain = static_cast<int>(reader.int_value(value, key, 0, kMaxDomainId));
    } else if (key == "vehicle") {
      spec.vehicle = reader.int_value(value, key, 0, 2147483647LL);
    } else if (key == "vars") {
      for (const auto& [var_name, var_value] : reader.entries(value, key, nullptr))
        spec.vars[var_name] = reader.string_value(var_value, key + "." + var_name);
    } else if (key == "processes") {
      has_processes = true;
      if (!value.IsSequence() || value.size() == 0)
        reader.fail(value, key, "expected a non-empty list of processes, got " + Reader::describe(value));
      for (std::size_t i = 0; i < value.size(); ++i) {
        const std::string path = "processes[" + std::to_string(i) + "]";
        ProcessSpec process = parse_process(reader, value[i], path);
        const auto [it, inserted] = first_index.emplace(process.name, i);
        if (!inserted)
          reader.fail(value[i]["name"], path + ".name",
                      "duplicate process name '" + process.name + "' (first used by processes[" +
                          std::to_string(it->second) + "])");
        spec.processes.push_back(std::move(process));
      }
    } else if (key == "arm") {
      arm_node = value;
      spec.arm = parse_arm(reader, value);
    } else if (key == "network") {
      spec.network = parse_network(reader, value);
    }
  }
  check_hosts(reader, root, spec);
  if (!has_processes) reader.fail(root, "processes", "missing required key");
  if (spec.arm) {
    const auto it = first_index.find(kArmProcessName);
    if (it != first_index.end())
      reader.fail(arm_node, "arm",
                  std::string("adds a process named '") + kArmProcessName + "', but processes[" +
                      std::to_string(it->second) + "] already has that name");
  }
  if (spec.name.empty()) {
    // Fall back to the file's stem so a minimal file still gets a readable run directory name.
    spec.name = std::filesystem::path(file_label).stem().string();
    if (!valid_launch_name(spec.name)) spec.name = "launch";
  }
  return spec;
}

}  // namespace

LaunchSpec parse_launch_text(const std::string& text, const std::string& file_label,
                             const std::string& directory) {
  const Reader reader(file_label);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& error) {
    const int line = error.mark.line >= 0 ? error.mark.line + 1 : 0;
    std::string where = line > 0 ? "column " + std::to_string(error.mark.column + 1) : "";
    throw LaunchFileError(file_label, line, "",
                          "YAML syntax error" + (where.empty() ? "" : " at " + where) + ": " + error.msg);
  }
  LaunchSpec spec = parse_root(reader, root, file_label);
  spec.file = file_label;
  spec.directory = directory;
  return spec;
}

LaunchSpec parse_launch_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LaunchFileError(path, 0, "", "cannot open launch file");
  std::ostringstream text;
  text << in.rdbuf();
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  const std::string directory = ec ? std::string(".") : absolute.parent_path().lexically_normal().string();
  return parse_launch_text(text.str(), path, directory);
}

}  // namespace pf::launch
