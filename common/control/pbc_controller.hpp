#pragma once
// The passivity-based controller of Guerrero-Sanchez et al. (2017): a position loop giving F_u,
// q_d (eq. 23) and f_th, and an attitude loop giving the body torque (eq. 34 with 20). Plain C++:
// the services and the in-process simulation call the same object, so they compute the same bits.
#include <Eigen/Geometry>

#include "control/pbc_config.hpp"

namespace pf::control {

struct Reference {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // p_d, world [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // dp_d/dt, world [m/s]
  double yaw = 0.0;                                    // [rad]
};

struct PositionLoopOutput {
  Eigen::Vector3d force_world = Eigen::Vector3d::Zero();  // F_u after limits [N]
  Eigen::Quaterniond q_desired = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_desired = Eigen::Vector3d::Zero();
  double thrust = 0.0;                                       // f_th = |F_u| after limits [N]
  Eigen::Vector3d position_error = Eigen::Vector3d::Zero();  // p - p_d
  Eigen::Vector3d velocity_error = Eigen::Vector3d::Zero();  // v - v_d
};

struct AttitudeLoopOutput {
  double thrust = 0.0;                                       // [N]
  Eigen::Vector3d torque_body = Eigen::Vector3d::Zero();     // tau of eq. 20 after limits [N m]
  Eigen::Vector3d attitude_error = Eigen::Vector3d::Zero();  // 2 ln q_e [rad]
};

// Eq. 23: the shortest rotation taking body z onto `force_world`. F_u straight down (no unique
// shortest rotation) gives a half turn about body x; F_u = 0 gives the identity.
Eigen::Quaterniond tilt_towards(const Eigen::Vector3d& force_world);

// q_d from eq. 23 composed with a heading: the tilt is computed in the yawed frame, so body z
// still points along F_u, and yaw = 0 gives eq. 23 unchanged.
Eigen::Quaterniond desired_attitude(const Eigen::Vector3d& force_world, double yaw);

class PbcController {
 public:
  explicit PbcController(const PbcConfig& config);

  // One position-loop update from a position/velocity measurement at time t [s].
  const PositionLoopOutput& update_position(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                                            const Reference& reference, double t);
  // One attitude-loop update, using the latest position-loop output.
  AttitudeLoopOutput update_attitude(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega_body) const;
  // The same attitude law towards a q_d chosen by the caller (omega_d = 0) with a given thrust, for
  // when no position loop runs (a failsafe descent). Limits apply as in update_attitude.
  AttitudeLoopOutput attitude_towards(const Eigen::Quaterniond& q_desired, double thrust,
                                      const Eigen::Quaterniond& q, const Eigen::Vector3d& omega_body) const;

  const PositionLoopOutput& position_output() const { return position_; }
  const PbcConfig& config() const { return config_; }
  void reset();

 private:
  Eigen::Vector3d limit_force(const Eigen::Vector3d& force_world) const;
  // Torque of eq. 20 with 34 before limits; fills out.attitude_error.
  void attitude_law(const Eigen::Quaterniond& q_desired, const Eigen::Vector3d& omega_desired,
                    const Eigen::Quaterniond& q, const Eigen::Vector3d& omega_body,
                    AttitudeLoopOutput& out) const;
  void apply_output_limits(AttitudeLoopOutput& out) const;

  PbcConfig config_;
  PositionLoopOutput position_;
  bool have_previous_ = false;
  double previous_t_ = 0.0;
  Eigen::Vector3d previous_rotation_vector_ = Eigen::Vector3d::Zero();
};

}  // namespace pf::control
