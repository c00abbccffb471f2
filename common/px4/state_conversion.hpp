#pragma once
// PX4's vehicle state into passiflight's IMU sample, and a mocap pose into PX4's external-vision
// odometry (BRIDGES.md 1.9), with the frame maps of frames.hpp. Plain structs, no DDS.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>

namespace pf::px4 {

// What the bridge reads of rt/fmu/out/vehicle_odometry (PX4 frames, as sent).
struct Px4Odometry {
  uint64_t timestamp_sample_us = 0;
  std::array<float, 3> position_ned{};
  std::array<float, 4> q_frd_to_ned{};  // w, x, y, z
  std::array<float, 3> velocity_ned{};
  std::array<float, 3> angular_velocity_frd{};
};

struct ImuSample {
  uint64_t stamp_ns = 0;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // FLU -> ENU
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();             // FLU
  Eigen::Vector3d accel_body = Eigen::Vector3d::Zero();             // FLU specific force (+g up at rest)
};

// PX4's odometry carries no acceleration: the specific force is the change of the world
// velocity between samples, minus gravity, in the body frame (what an accelerometer reads).
// The first sample, a NaN anywhere, and a repeated or backwards stamp give gravity only.
class OdometryToImu {
 public:
  explicit OdometryToImu(double gravity) : gravity_(gravity) {}
  // nullopt when the attitude or the rate is not finite (PX4's "unknown").
  std::optional<ImuSample> convert(const Px4Odometry& odometry);

 private:
  double gravity_;
  std::optional<std::pair<uint64_t, Eigen::Vector3d>> previous_;  // stamp [us], ENU velocity
};

// rt/fmu/in/vehicle_visual_odometry's content: pose_frame NED, velocity_frame NED, NaN unknown.
struct VisualOdometry {
  uint64_t timestamp_sample_us = 0;
  std::array<float, 3> position_ned{};
  std::array<float, 4> q{};  // FRD -> NED, w first, normalised in float
  std::array<float, 3> velocity_ned{};
  std::array<float, 3> angular_velocity_frd{};  // NaN: mocap does not measure it
  std::array<float, 3> position_variance{};     // NaN: let EKF2 use its parameters
  std::array<float, 3> orientation_variance{};
  std::array<float, 3> velocity_variance{};
};

VisualOdometry pose_to_visual_odometry(uint64_t stamp_ns, const Eigen::Vector3d& position_enu,
                                       const Eigen::Quaterniond& q_flu_to_enu,
                                       const Eigen::Vector3d& velocity_enu);

}  // namespace pf::px4
