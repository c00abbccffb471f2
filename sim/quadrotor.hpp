#pragma once
// Rigid-body quadrotor (paper Section 3): m p'' = q (0,0,f_th) q* + m gbar, J w' = tau - w x J w,
// q' = 1/2 q (x) (0, w). Integrated with fixed-step RK4 and the quaternion renormalised each step.
#include <Eigen/Geometry>

namespace pf::sim {

struct QuadrotorParams {
  double mass_kg = 0.4306;  // Parrot AR.Drone 2 (paper Section 5)
  double gravity = 9.81;
  Eigen::Vector3d inertia_diag = {2.04016e-3, 1.56771e-3, 3.51779e-3};  // [kg m^2]
};

struct RigidBodyState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // world [m/s]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body -> world
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();  // [rad/s]
};

struct ActuatorInput {
  double thrust = 0.0;                                    // along body z [N]
  Eigen::Vector3d torque_body = Eigen::Vector3d::Zero();  // [N m]
};

// Saturation a real vehicle imposes (a motor mixer's envelope, simplified); off by default.
struct ActuatorLimits {
  bool enabled = false;
  double max_thrust_n = 0.0;
  double max_torque_nm = 0.0;
};

ActuatorInput saturate(const ActuatorInput& input, const ActuatorLimits& limits);

// Specific force in body frame (what an accelerometer reads): thrust / m along body z.
Eigen::Vector3d specific_force_body(const ActuatorInput& input, const QuadrotorParams& params);

RigidBodyState rk4_step(const RigidBodyState& state, const ActuatorInput& input, const QuadrotorParams& params,
                        double dt);

// Non-finite, or beyond a generous envelope no flight of this vehicle reaches. Empty = fine.
std::string divergence_reason(const RigidBodyState& state);

}  // namespace pf::sim
