#include "math/quaternion.hpp"

#include <algorithm>
#include <cmath>

namespace pf::math {

Eigen::Vector3d quat_log(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d v = q.vec();
  const double n = v.norm();
  if (n == 0.0) return Eigen::Vector3d::Zero();
  return v * (std::atan2(n, q.w()) / n);
}

Eigen::Quaterniond quat_exp(const Eigen::Vector3d& u) {
  const double n = u.norm();
  if (n == 0.0) return Eigen::Quaterniond::Identity();
  const Eigen::Vector3d v = u * (std::sin(n) / n);
  return Eigen::Quaterniond(std::cos(n), v.x(), v.y(), v.z());
}

Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q) { return 2.0 * quat_log(q); }

Eigen::Quaterniond from_rotation_vector(const Eigen::Vector3d& r) { return quat_exp(0.5 * r); }

Eigen::Quaterniond short_way(const Eigen::Quaterniond& q) {
  if (q.w() >= 0.0) return q;
  return Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z());
}

double tilt_angle(const Eigen::Quaterniond& q) {
  const double cos_tilt = (q * Eigen::Vector3d::UnitZ()).z();
  return std::acos(std::clamp(cos_tilt, -1.0, 1.0));
}

Eigen::Quaterniond yaw_rotation(double yaw) {
  return Eigen::Quaterniond(std::cos(0.5 * yaw), 0.0, 0.0, std::sin(0.5 * yaw));
}

}  // namespace pf::math
