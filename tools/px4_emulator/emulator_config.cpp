#include "px4_emulator/emulator_config.hpp"

#include "config/yaml_config.hpp"

namespace pf::px4emu {

EmulatorConfig load_emulator_config(const std::string& path) {
  EmulatorConfig c;
  if (path.empty()) return c;
  const config::Node root = config::Node::load_file(path);
  root.require_map();
  root.require_keys_within({"release", "namespace", "system_id", "component_id", "params", "failsafe_action",
                            "boot_nav_state", "rates", "airframe", "vehicle", "plant_substeps", "initial",
                            "auto_land", "land_detector", "duration_s"});
  const config::Range positive{0.0, 1e9, true};

  if (root.has("release")) {
    std::string r;
    root.read_choice("release", r, {"v1.14", "v1.15"});
    c.release = *parse_release(r);
  }
  root.read("namespace", c.ns);
  int id = c.commander.system_id;
  root.read("system_id", id, {1, 255});
  c.commander.system_id = static_cast<std::uint8_t>(id);
  id = c.commander.component_id;
  root.read("component_id", id, {1, 255});
  c.commander.component_id = static_cast<std::uint8_t>(id);

  if (root.has("params")) {
    const auto p = root.child("params");
    p.require_keys_within({"COM_OF_LOSS_T", "COM_DISARM_LAND", "COM_DISARM_PRFLT"});
    p.read("COM_OF_LOSS_T", c.commander.com_of_loss_t_s, {0.0, 60.0, true});
    p.read("COM_DISARM_LAND", c.commander.com_disarm_land_s, {-1.0, 20.0});
    p.read("COM_DISARM_PRFLT", c.commander.com_disarm_prflt_s, {-1.0, 60.0});
  }
  if (root.has("failsafe_action")) {
    std::string a;
    root.read_choice("failsafe_action", a, {"land", "hold", "descend", "terminate", "disarm"});
    c.commander.failsafe_action = *parse_failsafe_action(a);
  }
  if (root.has("boot_nav_state")) {
    std::string b;
    root.read_choice("boot_nav_state", b, {"posctl", "auto_loiter"});
    c.commander.boot_nav_state = b == "posctl" ? nav::kPosctl : nav::kAutoLoiter;
  }
  if (root.has("rates")) {
    const auto r = root.child("rates");
    r.require_keys_within(
        {"rate_hz", "status_rate_hz", "odometry_rate_hz", "attitude_rate_hz", "report_period_s"});
    r.read("rate_hz", c.rate_hz, {1.0, 10000.0});
    r.read("status_rate_hz", c.status_rate_hz, {0.1, 1000.0});
    r.read("odometry_rate_hz", c.odometry_rate_hz, {0.0, 10000.0});
    r.read("attitude_rate_hz", c.attitude_rate_hz, {0.1, 10000.0});
    r.read("report_period_s", c.report_period_s, {0.05, 60.0});
    if (c.odometry_rate_hz > c.rate_hz) r.fail_key("odometry_rate_hz", "must not exceed rate_hz");
    if (c.attitude_rate_hz > c.rate_hz) r.fail_key("attitude_rate_hz", "must not exceed rate_hz");
  }
  if (root.has("airframe")) {
    const auto a = root.child("airframe");
    a.require_keys_within({"arm_length_m", "rotor_max_thrust_n", "yaw_moment_ratio_m"});
    a.read("arm_length_m", c.sim.airframe.arm_length_m, positive);
    a.read("rotor_max_thrust_n", c.sim.airframe.rotor_max_thrust_n, positive);
    a.read("yaw_moment_ratio_m", c.sim.airframe.yaw_moment_ratio_m, positive);
  }
  if (root.has("vehicle")) {
    const auto v = root.child("vehicle");
    v.require_keys_within({"mass_kg", "gravity", "inertia_diag"});
    v.read("mass_kg", c.sim.vehicle.mass_kg, positive);
    v.read("gravity", c.sim.vehicle.gravity, positive);
    v.read("inertia_diag", c.sim.vehicle.inertia_diag, positive);
  }
  int substeps = static_cast<int>(c.sim.substeps);
  root.read("plant_substeps", substeps, {1, 1000});
  c.sim.substeps = static_cast<std::uint32_t>(substeps);
  if (root.has("initial")) {
    const auto i = root.child("initial");
    i.require_keys_within({"position_ned", "yaw_deg"});
    i.read("position_ned", c.sim.initial_position_ned, {-1000.0, 1000.0});
    if (c.sim.initial_position_ned.z() > 0.0)
      i.fail_key("position_ned", "down must be <= 0 (the ground is at 0)");
    i.read("yaw_deg", c.sim.initial_yaw_deg, {-360.0, 360.0});
  }
  if (root.has("auto_land")) {
    const auto l = root.child("auto_land");
    l.require_keys_within({"descent_speed_mps", "position_gain", "velocity_gain", "max_horizontal_accel",
                           "max_climb_speed_mps", "attitude_gain", "rate_damping"});
    auto& g = c.sim.level;
    l.read("descent_speed_mps", g.descent_speed_mps, {0.05, 5.0});
    l.read("position_gain", g.position_gain, positive);
    l.read("velocity_gain", g.velocity_gain, positive);
    l.read("max_horizontal_accel", g.max_horizontal_accel, positive);
    l.read("max_climb_speed_mps", g.max_climb_speed_mps, positive);
    l.read("attitude_gain", g.attitude_gain, positive);
    l.read("rate_damping", g.rate_damping, positive);
  }
  if (root.has("land_detector")) {
    const auto d = root.child("land_detector");
    d.require_keys_within({"max_height_m", "max_speed_mps"});
    d.read("max_height_m", c.sim.landed_max_height_m, positive);
    d.read("max_speed_mps", c.sim.landed_max_speed_mps, positive);
  }
  root.read("duration_s", c.duration_s, {0.0, 1e7});
  return c;
}

}  // namespace pf::px4emu
