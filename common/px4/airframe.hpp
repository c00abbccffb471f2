#pragma once
// Newtons and newton-metres to PX4's normalised thrust and torque setpoints, for a symmetric
// quad-X whose PX4 control allocation (CA_*) matches the real geometry. PX4 normalises each
// column of its mix (BRIDGES.md 1.8, derived): all four motors at full throttle is thrust -1,
// a roll or pitch torque of 1 drives the motors differentially by +-1/sqrt(2), a yaw torque of 1
// by +-1. So only three constants matter:
//   thrust_z = -T / (4 T_max),  tau_xy = tau / (2 d T_max),  tau_z = tau_z / (4 k_m T_max).
// Exact only where thrust is linear in the motor command (PX4's THR_MDL_FAC tuned).
#include <Eigen/Core>
#include <string>

namespace pf::px4 {

struct QuadXAirframe {
  double arm_length_m = 0.0;            // hub to rotor axis, d
  double max_thrust_per_rotor_n = 0.0;  // T_max, one rotor at full throttle
  double yaw_moment_ratio_m = 0.0;      // k_m: rotor drag torque / rotor thrust
};

// Empty if every constant is finite and positive, otherwise "<key> must be ... (got ...)",
// naming the config key (arm_length_m, max_thrust_per_rotor_n, yaw_moment_ratio_m).
std::string airframe_error(const QuadXAirframe& airframe);

// Body FRD, normalised, each component clamped to PX4's [-1, 1] (thrust to [-1, 0]: a quadrotor
// cannot push down).
struct NormalisedSetpoint {
  Eigen::Vector3f thrust_frd = Eigen::Vector3f::Zero();
  Eigen::Vector3f torque_frd = Eigen::Vector3f::Zero();
  bool clamped = false;  // some component was outside [-1, 1] before clamping
};

// thrust_n along body +z (FLU, up), torque_flu [N m] about the FLU axes.
NormalisedSetpoint normalise(const QuadXAirframe& airframe, double thrust_n,
                             const Eigen::Vector3d& torque_flu);

// The fraction of full throttle that hovers mass_kg: m g / (4 T_max) (PX4's MPC_THR_HOVER).
double hover_throttle(const QuadXAirframe& airframe, double mass_kg, double gravity);
// Empty if a quad with this airframe can hover and still control its attitude (hover throttle
// in [0.1, 0.8]); otherwise why not, with the numbers.
std::string hover_check(const QuadXAirframe& airframe, double mass_kg, double gravity);

}  // namespace pf::px4
