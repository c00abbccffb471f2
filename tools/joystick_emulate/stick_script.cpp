#include "joystick_emulate/stick_script.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "config/yaml_config.hpp"

namespace pf::joystick_emulate {
namespace {
using joystick::Axis;
using joystick::Button;

template <class E, std::size_t N>
std::optional<E> find_name(const std::string& name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (name == joystick::to_string(static_cast<E>(i))) return static_cast<E>(i);
  }
  return std::nullopt;
}

StickScript parse(const config::Node& root, const std::string& mapping_override) {
  root.require_map();
  root.require_keys_within({"mapping", "press_s", "events", "description"});
  StickScript script;
  script.mapping_name = "dualshock3";
  root.read("mapping", script.mapping_name);
  if (!mapping_override.empty()) script.mapping_name = mapping_override;
  const auto mapping = joystick::load_mapping(script.mapping_name);
  for (const auto& b : mapping.axes) script.axes = std::max(script.axes, b.index + 1);
  for (int b : mapping.buttons) script.buttons = std::max(script.buttons, b + 1);
  double press_s = 0.1;
  root.read("press_s", press_s, {0.0, 10.0, true});
  const auto events = root.child("events");
  if (!events.is_sequence() || events.size() == 0) events.fail("expected a non-empty list of events");
  double last_t = 0.0;
  std::vector<ScriptStep> releases;  // press releases, merged in time order below
  for (std::size_t i = 0; i < events.size(); ++i) {
    const auto e = events.at(i);
    e.require_map();
    e.require_keys_within({"t", "connect", "disconnect", "press", "hold", "release", "axis", "value"});
    double t = -1.0;
    if (!e.has("t")) e.fail("missing key 't' (seconds from the start)");
    e.read("t", t, {0.0, 86400.0});
    if (t < last_t) e.fail_key("t", "times must not decrease (previous " + std::to_string(last_t) + ")");
    last_t = t;
    ScriptStep step;
    step.t_s = t;
    const int kinds = e.has("connect") + e.has("disconnect") + e.has("press") + e.has("hold") +
                      e.has("release") + e.has("axis");
    if (kinds != 1) e.fail("expected exactly one of connect, disconnect, press, hold, release, axis");
    if (e.has("connect") || e.has("disconnect")) {
      step.kind = e.has("connect") ? ScriptStep::Kind::Connect : ScriptStep::Kind::Disconnect;
      step.text = e.has("connect") ? "connect" : "disconnect";
      script.steps.push_back(step);
      continue;
    }
    if (e.has("axis")) {
      std::string name;
      e.read("axis", name);
      const auto axis = find_name<Axis, joystick::kAxisCount>(name);
      if (!axis) e.fail_key("axis", "unknown axis '" + name + "' (forward, left, up, yaw)");
      const auto& binding = mapping.axes[static_cast<std::size_t>(*axis)];
      if (binding.index < 0) e.fail_key("axis", "'" + name + "' is not bound in mapping " + mapping.name);
      if (!e.has("value")) e.fail("missing key 'value' (-1..1)");
      double value = 0.0;
      e.read("value", value, {-1.0, 1.0});
      const double raw = std::round(value * 32767.0) * (binding.invert ? -1.0 : 1.0);
      step.kind = ScriptStep::Kind::Axis;
      step.number = static_cast<uint8_t>(binding.index);
      step.value = static_cast<int16_t>(raw);
      step.text = "axis " + name + " = " + std::to_string(value);
      script.steps.push_back(step);
      continue;
    }
    const char* key = e.has("press") ? "press" : e.has("hold") ? "hold" : "release";
    std::string name;
    e.read(key, name);
    const auto button = find_name<Button, joystick::kButtonCount>(name);
    if (!button) e.fail_key(key, "unknown button '" + name + "' (arm, disarm, kill, takeoff, land, source)");
    const int index = mapping.buttons[static_cast<std::size_t>(*button)];
    if (index < 0) e.fail_key(key, "'" + name + "' is not bound in mapping " + mapping.name);
    step.kind = ScriptStep::Kind::Button;
    step.number = static_cast<uint8_t>(index);
    step.value = std::string(key) == "release" ? 0 : 1;
    step.text = std::string(key) + " " + name;
    script.steps.push_back(step);
    if (std::string(key) == "press") {
      ScriptStep up = step;
      up.t_s = t + press_s;
      up.value = 0;
      up.text = "release " + name;
      releases.push_back(up);
    }
  }
  for (const auto& r : releases) {
    auto at = std::upper_bound(script.steps.begin(), script.steps.end(), r.t_s,
                               [](double t, const ScriptStep& s) { return t < s.t_s; });
    script.steps.insert(at, r);
  }
  script.end_s = script.steps.back().t_s;
  return script;
}
}  // namespace

StickScript parse_stick_script(const std::string& yaml_text, const std::string& file_label,
                               const std::string& mapping_override) {
  return parse(config::Node::parse_string(yaml_text, file_label), mapping_override);
}

StickScript load_stick_script(const std::string& path, const std::string& mapping_override) {
  return parse(config::Node::load_file(path), mapping_override);
}

}  // namespace pf::joystick_emulate
