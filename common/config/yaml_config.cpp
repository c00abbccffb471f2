#include "config/yaml_config.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace pf::config {
namespace {

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  return "a map";
}

std::string range_text(const Range& r) {
  std::ostringstream s;
  s << (r.min_exclusive ? "(" : "[") << r.min << ", " << r.max << "]";
  return s.str();
}

}  // namespace

Node::Node(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

Node Node::load_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_string(text.str(), file);
}

Node Node::parse_string(const std::string& text, const std::string& file_label) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    return Node(root, file_label, "");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file_label + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
}

std::string Node::key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void Node::fail(const std::string& reason) const {
  throw ConfigError(file_ + ": " + (path_.empty() ? std::string("(top level)") : path_) + ": " + reason);
}

void Node::fail_key(const std::string& key, const std::string& reason) const {
  throw ConfigError(file_ + ": " + key_path(key) + ": " + reason);
}

void Node::require_map() const {
  if (!node_.IsMap()) fail("expected a map of keys, got " + describe(node_));
}

bool Node::has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }

Node Node::child(const std::string& key) const {
  require_map();
  if (!has(key)) fail_key(key, "required key is missing");
  return Node(node_[key], file_, key_path(key));
}

Node Node::at(std::size_t index) const {
  if (!node_.IsSequence() || index >= node_.size()) fail("no element " + std::to_string(index));
  return Node(node_[index], file_, path_ + "[" + std::to_string(index) + "]");
}

void Node::require_keys_within(std::initializer_list<const char*> allowed) const {
  require_map();
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    bool known = false;
    std::string list;
    for (const char* a : allowed) {
      known = known || key == a;
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    if (!known) fail_key(key, "unknown key (allowed: " + list + ")");
  }
}

double Node::as_double(Range range) const {
  double value = 0.0;
  bool ok = node_.IsScalar();
  if (ok) {
    const std::string& text = node_.Scalar();
    // yaml-cpp accepts ".nan"/".inf"; std::stod would accept "nan" too: both are refused below.
    try {
      std::size_t used = 0;
      value = std::stod(text, &used);
      ok = used == text.size();
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok) {
      try {
        value = node_.as<double>();
        ok = true;
      } catch (const YAML::Exception&) {
        ok = false;
      }
    }
  }
  if (!ok) fail("expected a number, got " + describe(node_));
  if (!std::isfinite(value)) fail("expected a finite number, got " + describe(node_));
  const bool below = range.min_exclusive ? value <= range.min : value < range.min;
  if (below || value > range.max) fail("value " + node_.Scalar() + " is out of range " + range_text(range));
  return value;
}

std::string Node::as_string() const {
  if (!node_.IsScalar()) fail("expected a string, got " + describe(node_));
  return node_.Scalar();
}

Eigen::Vector3d Node::as_vector3(Range range) const {
  if (node_.IsScalar()) return Eigen::Vector3d::Constant(as_double(range));
  if (!node_.IsSequence() || node_.size() != 3) fail("expected one number or a list of 3 numbers, got " + describe(node_));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = at(static_cast<std::size_t>(i)).as_double(range);
  return v;
}

void Node::read(const std::string& key, double& out, Range range) const {
  if (has(key)) out = child(key).as_double(range);
}

void Node::read(const std::string& key, bool& out) const {
  if (!has(key)) return;
  Node c = child(key);
  try {
    if (c.node_.IsScalar()) {
      out = c.node_.as<bool>();
      return;
    }
  } catch (const YAML::Exception&) {
  }
  c.fail("expected true or false, got " + describe(c.node_));
}

void Node::read(const std::string& key, int& out, Range range) const {
  if (!has(key)) return;
  Node c = child(key);
  const double v = c.as_double(range);
  if (v != std::floor(v)) c.fail("expected an integer, got " + describe(c.node_));
  out = static_cast<int>(v);
}

void Node::read(const std::string& key, uint64_t& out) const {
  if (!has(key)) return;
  Node c = child(key);
  const double v = c.as_double({0.0, 1.8e19});
  if (v != std::floor(v)) c.fail("expected a non-negative integer, got " + describe(c.node_));
  out = c.node_.as<uint64_t>();
}

void Node::read(const std::string& key, std::string& out) const {
  if (has(key)) out = child(key).as_string();
}

void Node::read(const std::string& key, Eigen::Vector3d& out, Range range) const {
  if (has(key)) out = child(key).as_vector3(range);
}

void Node::read_choice(const std::string& key, std::string& out, std::initializer_list<const char*> choices) const {
  if (!has(key)) return;
  Node c = child(key);
  const std::string value = c.as_string();
  std::string list;
  for (const char* choice : choices) {
    if (value == choice) {
      out = value;
      return;
    }
    list += (list.empty() ? "" : ", ") + std::string(choice);
  }
  c.fail("'" + value + "' is not one of: " + list);
}

}  // namespace pf::config
