#include "px4_bridge/bridge_config.hpp"

#include "config/yaml_config.hpp"
#include "px4/release.hpp"

namespace pf::px4_bridge {

BridgeConfig load_bridge_config(const std::string& path) {
  BridgeConfig c;
  if (path.empty())
    throw config::ConfigError(
        "pf-px4-bridge needs --config FILE with the airframe constants (see "
        "services/px4_bridge/px4_bridge.yaml)");
  const config::Node root = config::Node::load_file(path);
  root.require_keys_within({"release", "namespace", "airframe", "vehicle", "px4", "offboard",
                            "visual_odometry", "loop_rate_hz", "status_period_s", "safety"});
  root.read("release", c.release);
  try {
    px4::find_release(c.release);
  } catch (const std::invalid_argument& e) {
    root.fail_key("release", e.what());
  }
  root.read("namespace", c.ns);
  const config::Range positive{0.0, 1e9, true};
  if (!root.has("airframe"))
    root.fail_key("airframe",
                  "missing: arm_length_m, max_thrust_per_rotor_n and yaw_moment_ratio_m are required");
  {
    const auto a = root.child("airframe");
    a.require_keys_within({"arm_length_m", "max_thrust_per_rotor_n", "yaw_moment_ratio_m"});
    for (const char* key : {"arm_length_m", "max_thrust_per_rotor_n", "yaw_moment_ratio_m"})
      if (!a.has(key))
        a.fail_key(key, "missing: the airframe constants have no default (README: flying a real PX4)");
    a.read("arm_length_m", c.airframe.arm_length_m, positive);
    a.read("max_thrust_per_rotor_n", c.airframe.max_thrust_per_rotor_n, positive);
    a.read("yaw_moment_ratio_m", c.airframe.yaw_moment_ratio_m, positive);
  }
  if (root.has("vehicle")) {
    const auto v = root.child("vehicle");
    v.require_keys_within({"mass_kg", "gravity"});
    v.read("mass_kg", c.mass_kg, positive);
    v.read("gravity", c.gravity, positive);
  }
  if (root.has("px4")) {
    const auto p = root.child("px4");
    p.require_keys_within({"target_system", "target_component", "source_system", "source_component"});
    int v = c.target_system;
    p.read("target_system", v, {0, 255});
    c.target_system = static_cast<uint8_t>(v);
    v = c.target_component;
    p.read("target_component", v, {0, 255});
    c.target_component = static_cast<uint8_t>(v);
    v = c.source_system;
    p.read("source_system", v, {0, 255});
    c.source_system = static_cast<uint8_t>(v);
    v = c.source_component;
    p.read("source_component", v, {0, 65535});
    c.source_component = static_cast<uint16_t>(v);
  }
  if (root.has("offboard")) {
    const auto o = root.child("offboard");
    o.require_keys_within({"heartbeat_rate_hz", "warmup_s", "ack_timeout_s", "command_attempts",
                           "entry_timeout_s", "px4_silent_after_s", "failsafe"});
    o.read("heartbeat_rate_hz", c.heartbeat_rate_hz, {2.0, 1000.0, true});
    o.read("warmup_s", c.offboard.warmup_s, {0.0, 60.0});
    o.read("ack_timeout_s", c.offboard.ack_timeout_s, positive);
    o.read("command_attempts", c.offboard.command_attempts, {1, 100});
    o.read("entry_timeout_s", c.offboard.entry_timeout_s, positive);
    o.read("px4_silent_after_s", c.offboard.px4_silent_after_s, positive);
    std::string failsafe = px4::to_string(c.offboard.failsafe);
    o.read_choice("failsafe", failsafe, {"land", "hold", "terminate"});
    c.offboard.failsafe = px4::parse_failsafe_action(failsafe);
  }
  c.offboard.heartbeat_period_s = 1.0 / c.heartbeat_rate_hz;
  if (root.has("visual_odometry")) {
    const auto v = root.child("visual_odometry");
    v.require_keys_within({"enabled", "rate_hz"});
    v.read("enabled", c.visual_odometry);
    v.read("rate_hz", c.visual_odometry_rate_hz, {1.0, 1000.0});
  }
  root.read("loop_rate_hz", c.loop_rate_hz, {10.0, 10000.0});
  root.read("status_period_s", c.status_period_s, positive);
  if (root.has("safety")) {
    const auto s = root.child("safety");
    s.require_keys_within({"command_timeout_s", "disarm_after_stale_s"});
    s.read("command_timeout_s", c.safety.command_timeout_s, positive);
    s.read("disarm_after_stale_s", c.safety.disarm_after_stale_s, positive);
  }
  if (c.safety.disarm_after_stale_s < c.safety.command_timeout_s)
    root.child("safety").fail("disarm_after_stale_s must not be shorter than command_timeout_s");
  return c;
}

}  // namespace pf::px4_bridge
