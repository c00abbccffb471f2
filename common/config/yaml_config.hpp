#pragma once
// Typed access to YAML configuration with errors that name the file, the key path and the reason,
// e.g. "lab.yaml: gains.k_pr: expected a finite number or 3 numbers, got 'abc'".
#include <Eigen/Core>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

namespace pf::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
};

class Node {
 public:
  Node(YAML::Node node, std::string file, std::string path);

  // Parses a YAML file; syntax errors name the file and line.
  static Node load_file(const std::string& file);
  static Node parse_string(const std::string& text, const std::string& file_label);

  bool has(const std::string& key) const;
  Node child(const std::string& key) const;  // throws if absent
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  const YAML::Node& raw() const { return node_; }
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  std::size_t size() const { return node_.size(); }
  Node at(std::size_t index) const;

  // Refuses keys outside the allowed set: a typo must not silently fall back to a default.
  void require_keys_within(std::initializer_list<const char*> allowed) const;
  void require_map() const;

  // Each reader overwrites `out` only when the key is present, so struct defaults stay defaults.
  void read(const std::string& key, double& out, Range range = {}) const;
  void read(const std::string& key, bool& out) const;
  void read(const std::string& key, int& out, Range range = {}) const;
  void read(const std::string& key, uint64_t& out) const;
  void read(const std::string& key, std::string& out) const;
  // A 3-vector accepts either one number (applied to every axis) or a list of 3 numbers.
  void read(const std::string& key, Eigen::Vector3d& out, Range range = {}) const;
  void read_choice(const std::string& key, std::string& out, std::initializer_list<const char*> choices) const;

  double as_double(Range range = {}) const;
  std::string as_string() const;
  Eigen::Vector3d as_vector3(Range range = {}) const;

  [[noreturn]] void fail(const std::string& reason) const;
  [[noreturn]] void fail_key(const std::string& key, const std::string& reason) const;

 private:
  std::string key_path(const std::string& key) const;
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace pf::config
