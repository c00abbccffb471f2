#include "joystick/mapping.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

#include "config/data_path.hpp"
#include "config/yaml_config.hpp"

namespace pf::joystick {
namespace {

constexpr const char* kMappingDir = "common/joystick/mappings";
constexpr std::array<Axis, kAxisCount> kAxes{Axis::Forward, Axis::Left, Axis::Up, Axis::Yaw};
constexpr std::array<Button, kButtonCount> kButtons{Button::Arm,     Button::Disarm, Button::Kill,
                                                    Button::Takeoff, Button::Land,   Button::Source};

template <typename Enum, std::size_t N>
std::string names_of(const std::array<Enum, N>& all) {
  std::string list;
  for (Enum e : all) list += (list.empty() ? "" : ", ") + std::string(to_string(e));
  return list;
}

template <typename Enum, std::size_t N>
bool from_string(const std::string& text, const std::array<Enum, N>& all, Enum& out) {
  for (Enum e : all) {
    if (text == to_string(e)) {
      out = e;
      return true;
    }
  }
  return false;
}

void parse_axes(const config::Node& axes, GamepadMapping& m) {
  axes.require_map();
  std::map<int, Axis> owner;
  std::array<bool, kAxisCount> seen{};
  for (const auto& kv : axes.raw()) {
    const std::string key = kv.first.as<std::string>();
    Axis a{};
    if (!from_string(key, kAxes, a))
      axes.fail_key(key, "unknown axis function (known: " + names_of(kAxes) + ")");
    // yaml-cpp keeps a repeated key; the second one must not silently lose to the first.
    if (seen[static_cast<std::size_t>(a)]) axes.fail_key(key, "bound twice");
    seen[static_cast<std::size_t>(a)] = true;
    const config::Node b = axes.child(key);
    b.require_keys_within({"index", "invert"});
    if (!b.has("index")) b.fail_key("index", "required key is missing");
    AxisBinding binding;
    b.read("index", binding.index, {0.0, static_cast<double>(kMaxAxes - 1)});
    b.read("invert", binding.invert);
    if (const auto it = owner.find(binding.index); it != owner.end()) {
      b.fail_key("index",
                 "axis " + std::to_string(binding.index) + " is already bound to " + to_string(it->second));
    }
    owner.emplace(binding.index, a);
    m.binding(a) = binding;
  }
}

void parse_buttons(const config::Node& buttons, GamepadMapping& m) {
  buttons.require_map();
  std::map<int, Button> owner;
  std::array<bool, kButtonCount> seen{};
  for (const auto& kv : buttons.raw()) {
    const std::string key = kv.first.as<std::string>();
    Button b{};
    if (!from_string(key, kButtons, b)) {
      buttons.fail_key(key, "unknown button function (known: " + names_of(kButtons) + ")");
    }
    if (seen[static_cast<std::size_t>(b)]) buttons.fail_key(key, "bound twice");
    seen[static_cast<std::size_t>(b)] = true;
    int index = -1;
    buttons.read(key, index, {0.0, static_cast<double>(kMaxButtons - 1)});
    if (const auto it = owner.find(index); it != owner.end()) {
      buttons.fail_key(key,
                       "button " + std::to_string(index) + " is already bound to " + to_string(it->second));
    }
    owner.emplace(index, b);
    m.button_index(b) = index;
  }
}

GamepadMapping parse(const config::Node& root) {
  root.require_keys_within({"name", "axes", "buttons"});
  GamepadMapping m;
  m.name = std::filesystem::path(root.file()).stem().string();
  root.read("name", m.name);
  parse_axes(root.child("axes"), m);
  parse_buttons(root.child("buttons"), m);
  return m;
}

}  // namespace

const char* to_string(Axis a) {
  switch (a) {
    case Axis::Forward:
      return "forward";
    case Axis::Left:
      return "left";
    case Axis::Up:
      return "up";
    case Axis::Yaw:
      return "yaw";
  }
  return "?";
}

const char* to_string(Button b) {
  switch (b) {
    case Button::Arm:
      return "arm";
    case Button::Disarm:
      return "disarm";
    case Button::Kill:
      return "kill";
    case Button::Takeoff:
      return "takeoff";
    case Button::Land:
      return "land";
    case Button::Source:
      return "source";
  }
  return "?";
}

double GamepadMapping::axis(const GamepadState& s, Axis a) const {
  const AxisBinding& b = binding(a);
  if (b.index < 0 || static_cast<std::size_t>(b.index) >= s.axes.size()) return 0.0;
  // -32768 is a valid s16 but outside the API's range: clamping keeps it from exceeding 1.
  const double v =
      std::clamp(static_cast<double>(s.axes[static_cast<std::size_t>(b.index)]) / 32767.0, -1.0, 1.0);
  return b.invert ? -v : v;
}

bool GamepadMapping::pressed(const GamepadState& s, Button b) const {
  const int index = button_index(b);
  if (index < 0 || static_cast<std::size_t>(index) >= s.buttons.size()) return false;
  return s.buttons[static_cast<std::size_t>(index)];
}

GamepadMapping parse_mapping(const std::string& yaml_text, const std::string& file_label) {
  return parse(config::Node::parse_string(yaml_text, file_label));
}

GamepadMapping load_mapping_file(const std::string& path) { return parse(config::Node::load_file(path)); }

GamepadMapping load_mapping(const std::string& name_or_path) {
  return load_mapping_file(config::resolve_named_file(name_or_path, kMappingDir).string());
}

std::vector<std::string> shipped_mappings() {
  std::vector<std::string> names;
  const std::filesystem::path dir = config::data_dir() / kMappingDir;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml")
      names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace pf::joystick
