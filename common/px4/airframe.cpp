#include "px4/airframe.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pf::px4 {

std::string airframe_error(const QuadXAirframe& a) {
  auto check = [](const char* key, double v) -> std::string {
    if (std::isfinite(v) && v > 0.0) return "";
    return fmt::format("{} must be a positive number (got {})", key, v);
  };
  for (const auto& e :
       {check("arm_length_m", a.arm_length_m), check("max_thrust_per_rotor_n", a.max_thrust_per_rotor_n),
        check("yaw_moment_ratio_m", a.yaw_moment_ratio_m)}) {
    if (!e.empty()) return e;
  }
  return "";
}

NormalisedSetpoint normalise(const QuadXAirframe& a, double thrust_n, const Eigen::Vector3d& torque_flu) {
  const double t_max = a.max_thrust_per_rotor_n;
  // FLU -> FRD: thrust up along +z_FLU is -z_FRD; torques about y and z change sign.
  const double raw_thrust_z = -thrust_n / (4.0 * t_max);
  const Eigen::Vector3d raw_torque(torque_flu.x() / (2.0 * a.arm_length_m * t_max),
                                   -torque_flu.y() / (2.0 * a.arm_length_m * t_max),
                                   -torque_flu.z() / (4.0 * a.yaw_moment_ratio_m * t_max));
  NormalisedSetpoint out;
  const double thrust_z = std::clamp(raw_thrust_z, -1.0, 0.0);
  out.clamped = thrust_z != raw_thrust_z;
  out.thrust_frd = Eigen::Vector3f(0.0f, 0.0f, static_cast<float>(thrust_z));
  for (int i = 0; i < 3; ++i) {
    const double v = std::clamp(raw_torque[i], -1.0, 1.0);
    out.clamped = out.clamped || v != raw_torque[i];
    out.torque_frd[i] = static_cast<float>(v);
  }
  return out;
}

double hover_throttle(const QuadXAirframe& a, double mass_kg, double gravity) {
  return mass_kg * gravity / (4.0 * a.max_thrust_per_rotor_n);
}

std::string hover_check(const QuadXAirframe& a, double mass_kg, double gravity) {
  const double h = hover_throttle(a, mass_kg, gravity);
  if (!std::isfinite(h) || h >= 1.0)
    return fmt::format(
        "cannot hover: {:.3f} kg needs {:.2f} N, four rotors give {:.2f} N (max_thrust_per_rotor_n)", mass_kg,
        mass_kg * gravity, 4.0 * a.max_thrust_per_rotor_n);
  if (h > 0.8)
    return fmt::format("hover throttle {:.2f} leaves too little margin for attitude control (above 0.8)", h);
  if (h < 0.1)
    return fmt::format(
        "hover throttle {:.2f} is implausibly low (below 0.1): check max_thrust_per_rotor_n and the mass", h);
  return "";
}

}  // namespace pf::px4
