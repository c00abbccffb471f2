#include "control/pbc_config.hpp"

#include <numbers>

#include "config/data_path.hpp"

namespace pf::control {

void apply_profile_yaml(const config::Node& node, ControllerProfile& profile) {
  using config::Range;
  node.require_keys_within({"name", "description", "vehicle", "rates", "gains", "omega_desired", "thrust_law",
                            "short_way", "limits"});
  node.read("name", profile.name);
  PbcConfig& c = profile.pbc;
  const Range positive{0.0, std::numeric_limits<double>::infinity(), true};
  const Range non_negative{0.0, std::numeric_limits<double>::infinity()};
  if (node.has("vehicle")) {
    const auto v = node.child("vehicle");
    v.require_keys_within({"mass_kg", "gravity", "inertia_diag"});
    v.read("mass_kg", c.mass_kg, positive);
    v.read("gravity", c.gravity, positive);
    v.read("inertia_diag", c.inertia_diag, positive);
  }
  if (node.has("rates")) {
    const auto r = node.child("rates");
    r.require_keys_within({"attitude_hz", "position_hz"});
    r.read("attitude_hz", profile.attitude_rate_hz, {1.0, 1e6});
    r.read("position_hz", profile.position_rate_hz, {1.0, 1e6});
  }
  if (node.has("gains")) {
    const auto g = node.child("gains");
    g.require_keys_within({"k_pt", "k_vt", "k_pr", "k_vr"});
    g.read("k_pt", c.gains.k_pt, non_negative);
    g.read("k_vt", c.gains.k_vt, non_negative);
    g.read("k_pr", c.gains.k_pr, non_negative);
    g.read("k_vr", c.gains.k_vr, non_negative);
  }
  std::string omega = c.omega_desired == OmegaDesired::Zero ? "zero" : "derivative";
  node.read_choice("omega_desired", omega, {"derivative", "zero"});
  c.omega_desired = omega == "zero" ? OmegaDesired::Zero : OmegaDesired::Derivative;
  std::string thrust = c.thrust_law == ThrustLaw::Norm ? "norm" : "body_z_projection";
  node.read_choice("thrust_law", thrust, {"norm", "body_z_projection"});
  c.thrust_law = thrust == "norm" ? ThrustLaw::Norm : ThrustLaw::BodyZProjection;
  node.read("short_way", c.short_way);
  if (node.has("limits")) {
    const auto l = node.child("limits");
    l.require_keys_within({"enabled", "min_thrust_n", "max_thrust_n", "max_tilt_deg", "max_torque_nm"});
    l.read("enabled", c.limits.enabled);
    l.read("min_thrust_n", c.limits.min_thrust_n, non_negative);
    l.read("max_thrust_n", c.limits.max_thrust_n, positive);
    double tilt_deg = c.limits.max_tilt_rad * 180.0 / std::numbers::pi;
    l.read("max_tilt_deg", tilt_deg, {1.0, 180.0});
    c.limits.max_tilt_rad = tilt_deg * std::numbers::pi / 180.0;
    l.read("max_torque_nm", c.limits.max_torque_nm, positive);
    if (c.limits.min_thrust_n > c.limits.max_thrust_n) l.fail("min_thrust_n exceeds max_thrust_n");
  }
}

ControllerProfile load_profile_file(const std::string& path) {
  ControllerProfile profile;
  apply_profile_yaml(config::Node::load_file(path), profile);
  return profile;
}

ControllerProfile load_profile(const std::string& name_or_path) {
  return load_profile_file(config::resolve_named_file(name_or_path, "common/control/profiles").string());
}

}  // namespace pf::control
