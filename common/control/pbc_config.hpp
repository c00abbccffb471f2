#pragma once
// Typed configuration of the PBC law (paper eq. 34 with 23 and 20), with the paper's values as
// defaults, and a controller profile = law + the loop rates it is meant for.
#include <Eigen/Core>
#include <limits>
#include <string>

#include "config/yaml_config.hpp"

namespace pf::control {

enum class OmegaDesired { Derivative, Zero };  // omega_d = d/dt(2 ln q_d) as in the paper, or 0
enum class ThrustLaw { Norm, BodyZProjection };  // f_th = |F_u| (paper) or F_u . body z

struct PbcGains {
  Eigen::Vector3d k_pt = Eigen::Vector3d::Constant(5.0);   // position stiffness [N/m]
  Eigen::Vector3d k_vt = Eigen::Vector3d::Constant(4.0);   // translational damping [N s/m]
  Eigen::Vector3d k_pr = Eigen::Vector3d::Constant(50.0);  // attitude stiffness [N m/rad]
  Eigen::Vector3d k_vr = Eigen::Vector3d::Constant(10.0);  // rotational damping [N m s/rad]
};

struct PbcLimits {
  bool enabled = false;  // off reproduces the paper exactly
  double min_thrust_n = 0.0;
  double max_thrust_n = std::numeric_limits<double>::infinity();
  double max_tilt_rad = std::numeric_limits<double>::infinity();
  double max_torque_nm = std::numeric_limits<double>::infinity();  // per body axis
};

struct PbcConfig {
  double mass_kg = 0.4306;
  double gravity = 9.81;
  Eigen::Vector3d inertia_diag = {2.04016e-3, 1.56771e-3, 3.51779e-3};  // [kg m^2]
  PbcGains gains;
  PbcLimits limits;
  OmegaDesired omega_desired = OmegaDesired::Derivative;
  ThrustLaw thrust_law = ThrustLaw::Norm;
  bool short_way = true;  // choose the sign of q_e with w >= 0 (no unwinding)
};

struct ControllerProfile {
  std::string name = "paper";
  PbcConfig pbc;
  double attitude_rate_hz = 4000.0;
  double position_rate_hz = 4000.0;
};

// Overlays the keys present in `node` on `profile`; refuses unknown keys and bad values.
void apply_profile_yaml(const config::Node& node, ControllerProfile& profile);
ControllerProfile load_profile_file(const std::string& path);
// "paper", "lab" or a path to a YAML file.
ControllerProfile load_profile(const std::string& name_or_path);

}  // namespace pf::control
