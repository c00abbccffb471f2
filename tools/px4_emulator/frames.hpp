#pragma once
// PX4's frames (world NED, body FRD) against passiflight's (world ENU, body FLU), written as the
// two rotations they are rather than as per-component formulas, so this file and the bridge's
// closed forms are independent derivations of the same mapping.
#include <Eigen/Geometry>

#include "sim/quadrotor.hpp"

namespace pf::px4emu {

// Coordinates of a world vector: v_ned = kNedFromEnu * v_enu (North = ENU y, East = ENU x, Down = -Up).
Eigen::Matrix3d ned_from_enu();
// Coordinates of a body vector: v_frd = frd_from_flu * v_flu (a half turn about the shared forward axis).
Eigen::Matrix3d frd_from_flu();

Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& v);
Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& v);
Eigen::Vector3d flu_to_frd(const Eigen::Vector3d& v);
Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& v);

// Attitudes body -> world: R_ned_frd = N R_enu_flu B^T with N = ned_from_enu, B = frd_from_flu.
Eigen::Quaterniond enu_flu_to_ned_frd(const Eigen::Quaterniond& q_enu_flu);
Eigen::Quaterniond ned_frd_to_enu_flu(const Eigen::Quaterniond& q_ned_frd);

// The vehicle's state as PX4 sees it.
struct NedState {
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_ned_frd = Eigen::Quaterniond::Identity();  // body FRD -> world NED
  Eigen::Vector3d omega_frd = Eigen::Vector3d::Zero();
};

NedState to_ned(const sim::RigidBodyState& enu);
sim::RigidBodyState to_enu(const NedState& ned);

// Yaw of a body->NED attitude [rad], positive clockwise seen from above (east of north).
double yaw_ned(const Eigen::Quaterniond& q_ned_frd);

}  // namespace pf::px4emu
