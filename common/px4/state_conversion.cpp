#include "px4/state_conversion.hpp"

#include <cmath>
#include <limits>

#include "px4/frames.hpp"

namespace pf::px4 {

namespace {
Eigen::Vector3d vec(const std::array<float, 3>& a) { return {a[0], a[1], a[2]}; }
std::array<float, 3> arr(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
}  // namespace

std::optional<ImuSample> OdometryToImu::convert(const Px4Odometry& o) {
  const Eigen::Quaterniond q_ned(o.q_frd_to_ned[0], o.q_frd_to_ned[1], o.q_frd_to_ned[2], o.q_frd_to_ned[3]);
  const Eigen::Vector3d omega_frd = vec(o.angular_velocity_frd);
  if (!q_ned.coeffs().allFinite() || q_ned.norm() < 0.5 || !omega_frd.allFinite()) return std::nullopt;
  ImuSample imu;
  imu.stamp_ns = o.timestamp_sample_us * 1000ull;
  imu.orientation = attitude_ned_frd_to_enu_flu(q_ned.normalized()).normalized();
  imu.omega_body = frd_to_flu(omega_frd);
  const Eigen::Vector3d velocity_enu = ned_to_enu(vec(o.velocity_ned));
  Eigen::Vector3d accel_world = Eigen::Vector3d::Zero();
  if (velocity_enu.allFinite()) {
    if (previous_ && o.timestamp_sample_us > previous_->first) {
      const double dt = static_cast<double>(o.timestamp_sample_us - previous_->first) * 1e-6;
      accel_world = (velocity_enu - previous_->second) / dt;
    }
    previous_ = std::make_pair(o.timestamp_sample_us, velocity_enu);
  } else {
    previous_.reset();
  }
  const Eigen::Vector3d specific_force_world = accel_world + Eigen::Vector3d(0.0, 0.0, gravity_);
  imu.accel_body = imu.orientation.conjugate() * specific_force_world;
  return imu;
}

VisualOdometry pose_to_visual_odometry(uint64_t stamp_ns, const Eigen::Vector3d& position_enu,
                                       const Eigen::Quaterniond& q_flu_to_enu,
                                       const Eigen::Vector3d& velocity_enu) {
  VisualOdometry v;
  v.timestamp_sample_us = stamp_ns / 1000ull;
  v.position_ned = arr(enu_to_ned(position_enu));
  const Eigen::Quaterniond q = attitude_enu_flu_to_ned_frd(q_flu_to_enu.normalized());
  // EKF2 refuses a quaternion whose float norm is off by more than 1e-5: normalise in float.
  Eigen::Vector4f qf(static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
                     static_cast<float>(q.z()));
  qf.normalize();
  v.q = {qf[0], qf[1], qf[2], qf[3]};
  v.velocity_ned =
      velocity_enu.allFinite() ? arr(enu_to_ned(velocity_enu)) : std::array<float, 3>{kNaN, kNaN, kNaN};
  v.angular_velocity_frd = {kNaN, kNaN, kNaN};
  v.position_variance = {kNaN, kNaN, kNaN};
  v.orientation_variance = {kNaN, kNaN, kNaN};
  v.velocity_variance = {kNaN, kNaN, kNaN};
  return v;
}

}  // namespace pf::px4
