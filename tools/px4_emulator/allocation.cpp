#include "px4_emulator/allocation.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pf::px4emu {
namespace {

struct Rotor {
  double x, y;  // FRD position / (d / sqrt 2)
  double spin;  // +1: turns counter-clockwise seen from above, so its drag yaws the body clockwise (+z FRD)
};
// PX4's quad-X numbering.
constexpr std::array<Rotor, 4> kRotors{{{1, 1, 1}, {-1, -1, 1}, {1, -1, -1}, {-1, 1, -1}}};

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace

QuadXAllocator::QuadXAllocator(const Airframe& airframe) : airframe_(airframe) {
  if (!(airframe.arm_length_m > 0) || !(airframe.rotor_max_thrust_n > 0) ||
      !(airframe.yaw_moment_ratio_m > 0))
    throw std::invalid_argument("airframe: arm length, rotor max thrust and yaw moment ratio must be > 0");
  const double a = airframe.arm_length_m / std::sqrt(2.0);
  for (std::size_t i = 0; i < kRotors.size(); ++i) {
    // A rotor at r = (x, y, 0) pushes F = (0, 0, -T): r x F = (-y T, x T, 0).
    effectiveness_(0, i) = 1.0;
    effectiveness_(1, i) = -kRotors[i].y * a;
    effectiveness_(2, i) = kRotors[i].x * a;
    effectiveness_(3, i) = kRotors[i].spin * airframe.yaw_moment_ratio_m;
  }
  mix_ = effectiveness_.inverse();
}

Wrench QuadXAllocator::scale(const Eigen::Vector3d& thrust_xyz, const Eigen::Vector3d& torque_xyz) const {
  const double d = airframe_.arm_length_m, t_max = airframe_.rotor_max_thrust_n,
               km = airframe_.yaw_moment_ratio_m;
  Wrench w;
  w.thrust_n = -finite_or_zero(thrust_xyz.z()) * 4.0 * t_max;
  w.torque_frd = Eigen::Vector3d(finite_or_zero(torque_xyz.x()) * 2.0 * d * t_max,
                                 finite_or_zero(torque_xyz.y()) * 2.0 * d * t_max,
                                 finite_or_zero(torque_xyz.z()) * 4.0 * km * t_max);
  return w;
}

Allocation QuadXAllocator::from_normalized(const Eigen::Vector3d& thrust_xyz,
                                           const Eigen::Vector3d& torque_xyz) const {
  return from_wrench(scale(thrust_xyz, torque_xyz));
}

Allocation QuadXAllocator::from_wrench(const Wrench& wanted) const {
  const Eigen::Vector4d rotor_thrust = mix_ * Eigen::Vector4d(wanted.thrust_n, wanted.torque_frd.x(),
                                                              wanted.torque_frd.y(), wanted.torque_frd.z());
  Allocation a;
  for (std::size_t i = 0; i < 4; ++i) {
    a.unclipped[i] = rotor_thrust[static_cast<Eigen::Index>(i)] / airframe_.rotor_max_thrust_n;
    a.motors[i] = std::clamp(a.unclipped[i], 0.0, 1.0);
    // Rounding at u = 0 or 1 exactly is not a saturation worth reporting.
    if (std::abs(a.motors[i] - a.unclipped[i]) > 1e-9) a.saturated = true;
  }
  // Always what the motors produce, so a clip shows in the physics as it would on a vehicle.
  a.applied = wrench_of(a.motors);
  return a;
}

Wrench QuadXAllocator::wrench_of(const std::array<double, 4>& motors) const {
  Eigen::Vector4d t;
  for (std::size_t i = 0; i < 4; ++i)
    t[static_cast<Eigen::Index>(i)] = motors[i] * airframe_.rotor_max_thrust_n;
  const Eigen::Vector4d w = effectiveness_ * t;
  return {w[0], Eigen::Vector3d(w[1], w[2], w[3])};
}

}  // namespace pf::px4emu
