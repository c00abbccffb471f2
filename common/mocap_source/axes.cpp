#include "mocap_source/axes.hpp"

#include <stdexcept>

namespace pf::mocap_source {

UpAxis parse_up_axis(const std::string& text) {
  if (text == "z-up") return UpAxis::Z;
  if (text == "y-up") return UpAxis::Y;
  throw std::invalid_argument("unknown axes preset '" + text + "' (z-up, y-up)");
}

const char* to_string(UpAxis axis) { return axis == UpAxis::Z ? "z-up" : "y-up"; }

Eigen::Matrix3d system_to_world(UpAxis axis) {
  if (axis == UpAxis::Z) return Eigen::Matrix3d::Identity();
  Eigen::Matrix3d r;
  r << 1, 0, 0,  //
      0, 0, -1,  //
      0, 1, 0;
  return r;
}

Eigen::Vector3d to_world(UpAxis axis, const Eigen::Vector3d& p) { return system_to_world(axis) * p; }

Eigen::Quaterniond to_world(UpAxis axis, const Eigen::Quaterniond& q) {
  // World-from-body = world-from-system * system-from-body.
  Eigen::Quaterniond out(Eigen::Quaterniond(system_to_world(axis)) * q);
  out.normalize();
  return out;
}

}  // namespace pf::mocap_source
