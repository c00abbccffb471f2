#pragma once
// Unit-quaternion helpers on Eigen::Quaterniond (Hamilton, body -> world), as the paper uses them:
// ln q is the 3-vector axis * (angle / 2), so 2 ln q is the rotation vector axis * angle.
#include <Eigen/Geometry>

namespace pf::math {

// ln of a unit quaternion: (v / |v|) * atan2(|v|, w); zero for |v| = 0. atan2 equals the paper's
// arccos(w) on unit quaternions but keeps full precision near w = +-1.
Eigen::Vector3d quat_log(const Eigen::Quaterniond& q);

// exp of a pure quaternion (0, u): (cos|u|, sin|u| u/|u|); exp(quat_log(q)) == q for unit q.
Eigen::Quaterniond quat_exp(const Eigen::Vector3d& u);

// 2 ln q: rotation axis times angle, angle in [0, 2 pi) (as stored; no sign choice).
Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q);
Eigen::Quaterniond from_rotation_vector(const Eigen::Vector3d& r);

// q and -q are one attitude; this picks the representative with w >= 0 (rotation angle <= pi).
Eigen::Quaterniond short_way(const Eigen::Quaterniond& q);

// Angle between body z and world z of attitude q, in [0, pi].
double tilt_angle(const Eigen::Quaterniond& q);

// Rotation about world z by yaw [rad].
Eigen::Quaterniond yaw_rotation(double yaw);

}  // namespace pf::math
