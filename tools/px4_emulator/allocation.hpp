#pragma once
// Quad-X control allocation as PX4's multicopter mixer does it for a symmetric airframe: the
// normalised thrust/torque setpoints become four motor commands u_i in [0, 1], clipped per motor.
// Unsaturated, the physical wrench is T = -thrust_z 4 T_max, tau_x = n_x 2 d T_max,
// tau_y = n_y 2 d T_max, tau_z = n_z 4 k_m T_max (body FRD).
#include <Eigen/Core>
#include <array>

namespace pf::px4emu {

struct Airframe {
  double arm_length_m = 0.18;         // hub to rotor axis, d
  double rotor_max_thrust_n = 2.5;    // per rotor at u = 1, T_max
  double yaw_moment_ratio_m = 0.016;  // rotor drag torque / rotor thrust, k_m
};

// Body FRD. thrust_n is the magnitude along -z (positive lifts the vehicle).
struct Wrench {
  double thrust_n = 0.0;
  Eigen::Vector3d torque_frd = Eigen::Vector3d::Zero();
};

struct Allocation {
  std::array<double, 4> motors{};     // PX4 quad-X order: front-right, rear-left, front-left, rear-right
  std::array<double, 4> unclipped{};  // before the [0, 1] clip
  bool saturated = false;
  Wrench applied;  // what the clipped motors produce
};

class QuadXAllocator {
 public:
  explicit QuadXAllocator(const Airframe& airframe);

  // Normalised FRD setpoints as PX4 receives them. Only thrust z counts for a multicopter; a
  // NaN component counts as 0 (PX4: NaN stops that axis).
  Allocation from_normalized(const Eigen::Vector3d& thrust_xyz, const Eigen::Vector3d& torque_xyz) const;
  Allocation from_wrench(const Wrench& wanted) const;
  Wrench wrench_of(const std::array<double, 4>& motors) const;

  // The physical wrench of unsaturated normalised setpoints (the documented scaling).
  Wrench scale(const Eigen::Vector3d& thrust_xyz, const Eigen::Vector3d& torque_xyz) const;
  const Airframe& airframe() const { return airframe_; }

 private:
  Airframe airframe_;
  Eigen::Matrix4d effectiveness_;  // [T; tau_x; tau_y; tau_z] = E * (per-rotor thrust [N])
  Eigen::Matrix4d mix_;            // E^-1
};

}  // namespace pf::px4emu
