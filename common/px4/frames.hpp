#pragma once
// passiflight's frames (world ENU, body FLU) to PX4's (world NED, body FRD) and back
// (BRIDGES.md 2). Every map here is its own inverse, so one function serves both directions.
// Vectors use exact reflections (swaps and sign flips) so no rounding creeps in; the attitude
// closed form is q_NED<-FRD = q_NE (x) q_ENU<-FLU (x) q_FB with q_NE = (0, s, s, 0), q_FB = (0, 1, 0, 0).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pf::px4 {

// World position, velocity, acceleration: (x, y, z)_ENU <-> (y, x, -z)_NED.
Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& v);
inline Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& v) { return enu_to_ned(v); }

// Body vectors (angular velocity, force, torque): (x, y, z)_FLU <-> (x, -y, -z)_FRD.
Eigen::Vector3d flu_to_frd(const Eigen::Vector3d& v);
inline Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& v) { return flu_to_frd(v); }

// Attitude, body -> world: q_ENU<-FLU <-> q_NED<-FRD, i.e. (w, x, y, z) -> (s)(w+z, x+y, x-y, w-z).
Eigen::Quaterniond attitude_enu_flu_to_ned_frd(const Eigen::Quaterniond& q);
inline Eigen::Quaterniond attitude_ned_frd_to_enu_flu(const Eigen::Quaterniond& q) {
  return attitude_enu_flu_to_ned_frd(q);
}

// Heading about the vertical: psi_NED = pi/2 - psi_ENU, wrapped to (-pi, pi].
double yaw_enu_to_ned(double yaw_enu);
inline double yaw_ned_to_enu(double yaw_ned) { return yaw_enu_to_ned(yaw_ned); }

}  // namespace pf::px4
