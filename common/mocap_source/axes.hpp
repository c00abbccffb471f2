#pragma once
// From a motion-capture system's axes to the project's world frame (ENU, z up).
//   z-up: the system's frame is used as it is (x, y, z), as Vicon and Motive with "Up Axis: Z".
//   y-up: Motive's default (right-handed, y up): p_enu = (x, -z, y), i.e. the system's -z is
//         world y and its y is world up; the orientation is rotated the same way,
//         q_enu = R q with R that rotation, so (qw; qx, qy, qz) -> (qw; qx, -qz, qy).
// Both are proper rotations (no mirror), so a right-handed body frame stays right-handed.
#include <Eigen/Geometry>
#include <string>

namespace pf::mocap_source {

enum class UpAxis { Z, Y };

UpAxis parse_up_axis(const std::string& text);  // "z-up" | "y-up"; throws std::invalid_argument
const char* to_string(UpAxis axis);

// The rotation taking system coordinates to world (ENU) coordinates.
Eigen::Matrix3d system_to_world(UpAxis axis);
Eigen::Vector3d to_world(UpAxis axis, const Eigen::Vector3d& p_system);
// body -> system becomes body -> world.
Eigen::Quaterniond to_world(UpAxis axis, const Eigen::Quaterniond& q_system);

}  // namespace pf::mocap_source
