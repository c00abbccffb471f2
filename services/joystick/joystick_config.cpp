#include "joystick/joystick_config.hpp"

#include "config/yaml_config.hpp"

namespace pf::joystick {
namespace {
JoystickServiceConfig read(const config::Node& root) {
  JoystickServiceConfig c;
  root.require_map();
  root.require_keys_within({"device", "mapping", "rate_hz", "reconnect_period_s", "silence_timeout_s",
                            "priority", "start_with", "takeover_on_stick", "takeoff_height_m", "deadband",
                            "expo", "limits", "workspace"});
  root.read("device", c.device);
  root.read("mapping", c.mapping);
  root.read("rate_hz", c.rate_hz, {1.0, 1000.0});
  root.read("reconnect_period_s", c.reconnect_period_s, {0.01, 60.0});
  root.read("silence_timeout_s", c.silence_timeout_s, {0.0, 3600.0});
  root.read("priority", c.priority, {0, 255});
  std::string start = to_string(c.pilot.start_with);
  root.read_choice("start_with", start, {"joystick", "mission"});
  c.pilot.start_with = start == "joystick" ? Owner::Joystick : Owner::Mission;
  root.read("takeover_on_stick", c.pilot.takeover_on_stick);
  root.read("deadband", c.pilot.shape.deadband, {0.0, 0.9});
  root.read("expo", c.pilot.shape.expo, {0.0, 1.0});
  if (root.has("limits")) {
    const auto l = root.child("limits");
    l.require_keys_within(
        {"max_speed_xy", "max_climb", "max_descent", "max_yaw_rate", "max_accel_xy", "max_accel_z"});
    const config::Range positive{0.0, 20.0, true};
    auto& limits = c.pilot.limits;
    l.read("max_speed_xy", limits.max_speed_xy, positive);
    l.read("max_climb", limits.max_climb, positive);
    l.read("max_descent", limits.max_descent, positive);
    l.read("max_yaw_rate", limits.max_yaw_rate, positive);
    l.read("max_accel_xy", limits.max_accel_xy, positive);
    l.read("max_accel_z", limits.max_accel_z, positive);
  }
  if (root.has("workspace")) {
    const auto w = root.child("workspace");
    w.require_keys_within({"min", "max", "margin"});
    auto& box = c.pilot.workspace;
    w.read("min", box.min, {-1000.0, 1000.0});
    w.read("max", box.max, {-1000.0, 1000.0});
    w.read("margin", box.margin, {0.0, 10.0});
    for (int i = 0; i < 3; ++i) {
      if (box.max[i] - box.min[i] <= 2.0 * box.margin) {
        w.fail("max - min must exceed twice the margin on every axis (axis " + std::to_string(i) + ")");
      }
    }
  }
  root.read("takeoff_height_m", c.pilot.takeoff_height_m, {0.0, 100.0, true});
  const auto& box = c.pilot.workspace;
  if (c.pilot.takeoff_height_m > box.max.z() - box.margin) {
    root.fail_key("takeoff_height_m",
                  "above the workspace (max z " + std::to_string(box.max.z()) + " - margin)");
  }
  return c;
}
}  // namespace

JoystickServiceConfig load_joystick_config(const std::string& path) {
  if (path.empty()) return {};
  return read(config::Node::load_file(path));
}

JoystickServiceConfig parse_joystick_config(const std::string& yaml_text, const std::string& label) {
  return read(config::Node::parse_string(yaml_text, label));
}

}  // namespace pf::joystick
