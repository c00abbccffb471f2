#include "plant/plant_config.hpp"

#include <numbers>

#include "config/yaml_config.hpp"

namespace pf::plant {
namespace {

std::vector<std::string> read_names(const config::Node& n, const std::string& key,
                                    std::vector<std::string> fallback) {
  if (!n.has(key)) return fallback;
  const config::Node list = n.child(key);
  if (!list.is_sequence()) list.fail("expected a list of names");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < list.size(); ++i) out.push_back(list.at(i).as_string());
  return out;
}

}  // namespace

std::string sensor_names_problem(const std::vector<std::string>& names) {
  // The clock names the asked sensors in bounded IDL sequences.
  if (names.size() > 8) return "at most 8 sensors, not " + std::to_string(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (std::string why = service::lockstep_node_problem(names[i]); !why.empty()) return why;
    for (std::size_t j = 0; j < i; ++j) {
      // Two sensors acking under one name would be counted as one.
      if (names[j] == names[i]) return "sensor '" + names[i] + "' is listed twice";
    }
  }
  return "";
}

PlantConfig load_plant_config(const std::string& path) {
  PlantConfig c;
  if (path.empty()) return c;
  const config::Node root = config::Node::load_file(path);
  root.require_keys_within({"clock", "profile", "rates", "plant_substeps", "duration_s", "vehicle",
                            "actuator_limits", "initial", "noise", "seed", "lockstep", "realtime", "ground",
                            "safety", "status_period_s"});
  std::string clock = service::to_string(c.clock);
  root.read_choice("clock", clock, {"lockstep", "realtime"});
  c.clock = service::parse_clock_mode(clock);
  root.read("profile", c.profile);
  if (root.has("rates")) {
    const auto r = root.child("rates");
    r.require_keys_within({"attitude_hz", "position_hz"});
    r.read("attitude_hz", c.attitude_rate_hz, {1.0, 1e6});
    r.read("position_hz", c.position_rate_hz, {1.0, 1e6});
  }
  int substeps = static_cast<int>(c.plant_substeps);
  root.read("plant_substeps", substeps, {1, 1000});
  c.plant_substeps = static_cast<uint32_t>(substeps);
  root.read("duration_s", c.duration_s, {0.0, 1e7});
  const config::Range positive{0.0, 1e9, true};
  if (root.has("vehicle")) {
    const auto v = root.child("vehicle");
    v.require_keys_within({"mass_kg", "gravity", "inertia_diag"});
    v.read("mass_kg", c.vehicle.mass_kg, positive);
    v.read("gravity", c.vehicle.gravity, positive);
    v.read("inertia_diag", c.vehicle.inertia_diag, positive);
  }
  if (root.has("actuator_limits")) {
    const auto a = root.child("actuator_limits");
    a.require_keys_within({"enabled", "max_thrust_n", "max_torque_nm"});
    a.read("enabled", c.actuator_limits.enabled);
    a.read("max_thrust_n", c.actuator_limits.max_thrust_n, positive);
    a.read("max_torque_nm", c.actuator_limits.max_torque_nm, positive);
  }
  if (root.has("ground")) {
    const auto g = root.child("ground");
    g.require_keys_within({"enabled", "height_m"});
    g.read("enabled", c.ground.enabled);
    g.read("height_m", c.ground.height_m, {-1000.0, 1000.0});
  }
  if (root.has("safety")) {
    const auto s = root.child("safety");
    s.require_keys_within({"command_timeout_s", "command_late_s", "disarm_after_stale_s"});
    s.read("command_timeout_s", c.safety.command_timeout_s, positive);
    s.read("command_late_s", c.safety.command_late_s, {0.0, 10.0});
    s.read("disarm_after_stale_s", c.safety.disarm_after_stale_s, positive);
  }
  root.read("status_period_s", c.status_period_s, positive);
  if (root.has("initial")) {
    const auto i = root.child("initial");
    i.require_keys_within({"position", "rpy_deg"});
    i.read("position", c.initial.position, {-1000.0, 1000.0});
    Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
    i.read("rpy_deg", rpy, {-360.0, 360.0});
    const double k = std::numbers::pi / 180.0;
    c.initial.orientation = Eigen::AngleAxisd(rpy.z() * k, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(rpy.y() * k, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(rpy.x() * k, Eigen::Vector3d::UnitX());
  }
  root.read_choice("noise", c.noise, {"none", "paper"});
  root.read("seed", c.seed);
  if (root.has("lockstep")) {
    const auto l = root.child("lockstep");
    l.require_keys_within({"sensors", "wait_for", "end_ack_from", "recorder_window_steps", "start_timeout_s",
                           "step_timeout_s", "arm_at_start", "lookahead"});
    l.read("arm_at_start", c.arm_at_start);
    l.read("lookahead", c.lookahead);
    c.lockstep_sensors = read_names(l, "sensors", c.lockstep_sensors);
    if (const std::string why = sensor_names_problem(c.lockstep_sensors); !why.empty())
      l.child("sensors").fail(why);
    c.wait_for = read_names(l, "wait_for", c.wait_for);
    c.end_ack_from = read_names(l, "end_ack_from", c.end_ack_from);
    l.read("recorder_window_steps", c.recorder_window_steps);
    l.read("start_timeout_s", c.start_timeout_s, positive);
    l.read("step_timeout_s", c.step_timeout_s, positive);
  }
  if (root.has("realtime")) {
    const auto r = root.child("realtime");
    r.require_keys_within({"wait_for"});
    c.realtime_wait_for = read_names(r, "wait_for", c.realtime_wait_for);
  }
  if (c.safety.disarm_after_stale_s < c.safety.command_timeout_s) {
    root.child("safety").fail("disarm_after_stale_s must not be shorter than command_timeout_s");
  }
  c.safety.limits_enabled = c.actuator_limits.enabled;
  c.safety.max_thrust_n = c.actuator_limits.max_thrust_n;
  c.safety.max_torque_nm = c.actuator_limits.max_torque_nm;
  return c;
}

}  // namespace pf::plant
