#include "px4/frames.hpp"

#include <cmath>

namespace pf::px4 {

Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }

Eigen::Vector3d flu_to_frd(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }

Eigen::Quaterniond attitude_enu_flu_to_ned_frd(const Eigen::Quaterniond& q) {
  const double s = std::sqrt(0.5);
  return Eigen::Quaterniond(s * (q.w() + q.z()), s * (q.x() + q.y()), s * (q.x() - q.y()),
                            s * (q.w() - q.z()));
}

double yaw_enu_to_ned(double yaw_enu) {
  double yaw = M_PI / 2.0 - yaw_enu;
  yaw = std::remainder(yaw, 2.0 * M_PI);
  if (yaw <= -M_PI) yaw += 2.0 * M_PI;
  return yaw;
}

}  // namespace pf::px4
