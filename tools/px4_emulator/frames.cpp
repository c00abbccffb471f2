#include "px4_emulator/frames.hpp"

#include <cmath>

namespace pf::px4emu {

Eigen::Matrix3d ned_from_enu() {
  // Columns: where the ENU axes e_E, e_N, e_U point in NED coordinates.
  Eigen::Matrix3d m;
  m.col(0) = Eigen::Vector3d(0, 1, 0);   // East
  m.col(1) = Eigen::Vector3d(1, 0, 0);   // North
  m.col(2) = Eigen::Vector3d(0, 0, -1);  // Up
  return m;
}

Eigen::Matrix3d frd_from_flu() {
  // Columns: where the FLU axes point in FRD coordinates (forward shared, left = -right, up = -down).
  Eigen::Matrix3d m;
  m.col(0) = Eigen::Vector3d(1, 0, 0);
  m.col(1) = Eigen::Vector3d(0, -1, 0);
  m.col(2) = Eigen::Vector3d(0, 0, -1);
  return m;
}

Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& v) { return ned_from_enu() * v; }
Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& v) { return ned_from_enu().transpose() * v; }
Eigen::Vector3d flu_to_frd(const Eigen::Vector3d& v) { return frd_from_flu() * v; }
Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& v) { return frd_from_flu().transpose() * v; }

namespace {
Eigen::Quaterniond canonical(Eigen::Quaterniond q) {
  q.normalize();
  // q and -q are the same attitude; w >= 0 keeps published values continuous and comparable.
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}
}  // namespace

Eigen::Quaterniond enu_flu_to_ned_frd(const Eigen::Quaterniond& q_enu_flu) {
  // A body vector in FRD coordinates goes to FLU (B^T), is rotated into ENU (R), then relabelled
  // NED (N). N and B are proper rotations (det +1), so the product is an attitude again.
  const Eigen::Matrix3d r = ned_from_enu() * q_enu_flu.toRotationMatrix() * frd_from_flu().transpose();
  return canonical(Eigen::Quaterniond(r));
}

Eigen::Quaterniond ned_frd_to_enu_flu(const Eigen::Quaterniond& q_ned_frd) {
  const Eigen::Matrix3d r = ned_from_enu().transpose() * q_ned_frd.toRotationMatrix() * frd_from_flu();
  return canonical(Eigen::Quaterniond(r));
}

NedState to_ned(const sim::RigidBodyState& enu) {
  NedState s;
  s.position_ned = enu_to_ned(enu.position);
  s.velocity_ned = enu_to_ned(enu.velocity);
  s.q_ned_frd = enu_flu_to_ned_frd(enu.orientation);
  s.omega_frd = flu_to_frd(enu.omega_body);
  return s;
}

sim::RigidBodyState to_enu(const NedState& ned) {
  sim::RigidBodyState s;
  s.position = ned_to_enu(ned.position_ned);
  s.velocity = ned_to_enu(ned.velocity_ned);
  s.orientation = ned_frd_to_enu_flu(ned.q_ned_frd);
  s.omega_body = frd_to_flu(ned.omega_frd);
  return s;
}

double yaw_ned(const Eigen::Quaterniond& q_ned_frd) {
  const Eigen::Vector3d forward = q_ned_frd * Eigen::Vector3d::UnitX();
  return std::atan2(forward.y(), forward.x());
}

}  // namespace pf::px4emu
