#include "joystick/setpoint_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace pf::joystick {
namespace {

void require_positive(double v, const char* name) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    throw std::invalid_argument(std::string("stick limits: ") + name +
                                " must be a positive finite number, got " + std::to_string(v));
  }
}

double stick(double v) { return std::isfinite(v) ? std::clamp(v, -1.0, 1.0) : 0.0; }

// The fastest speed from which a deceleration `accel` still stops within `distance`: sqrt(2 a d),
// in its exact form for steps of dt (speed n a dt covers a dt^2 n (n + 1) / 2 until it stops), so
// the set-point loses a dt per step up to the wall instead of a last jump to zero.
double braking_speed(double accel, double distance, double dt) {
  const double a_dt = accel * dt;
  return 0.5 * (std::sqrt(a_dt * a_dt + 8.0 * accel * std::max(distance, 0.0)) - a_dt);
}

}  // namespace

double wrap_angle(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double w = std::remainder(a, kTwoPi);  // [-pi, pi]
  if (w <= -std::numbers::pi) w += kTwoPi;
  return w;
}

SetpointIntegrator::SetpointIntegrator(const StickLimits& limits, const Workspace& workspace)
    : limits_(limits), workspace_(workspace) {
  require_positive(limits.max_speed_xy, "max_speed_xy");
  require_positive(limits.max_climb, "max_climb");
  require_positive(limits.max_descent, "max_descent");
  require_positive(limits.max_yaw_rate, "max_yaw_rate");
  require_positive(limits.max_accel_xy, "max_accel_xy");
  require_positive(limits.max_accel_z, "max_accel_z");
  if (!std::isfinite(workspace.margin) || workspace.margin < 0.0) {
    throw std::invalid_argument("workspace: margin must be a non-negative finite number");
  }
  if (!workspace.min.allFinite() || !workspace.max.allFinite()) {
    throw std::invalid_argument("workspace: min and max must be finite");
  }
  static constexpr const char* kAxisNames[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (!(workspace.min[i] < workspace.max[i] - 2.0 * workspace.margin)) {
      throw std::invalid_argument(std::string("workspace: on ") + kAxisNames[i] + " min " +
                                  std::to_string(workspace.min[i]) + " leaves no room below max " +
                                  std::to_string(workspace.max[i]) + " minus twice the margin");
    }
  }
  lo_ = workspace.min.array() + workspace.margin;
  // The floor is the ground, not a wall to overshoot: the set-point may go down to it, so a landing
  // ends on the ground.
  lo_.z() = workspace.min.z();
  hi_ = workspace.max.array() - workspace.margin;
  ref_.position = 0.5 * (lo_ + hi_);
}

void SetpointIntegrator::reset(const Eigen::Vector3d& position, double yaw) {
  for (int i = 0; i < 3; ++i) {
    ref_.position[i] =
        std::isfinite(position[i]) ? std::clamp(position[i], lo_[i], hi_[i]) : 0.5 * (lo_[i] + hi_[i]);
  }
  ref_.velocity.setZero();
  ref_.yaw = std::isfinite(yaw) ? wrap_angle(yaw) : 0.0;
  height_target_.reset();
}

void SetpointIntegrator::set_height_target(std::optional<double> z) {
  if (z && std::isfinite(*z)) {
    height_target_ = std::clamp(*z, lo_.z(), hi_.z());
  } else {
    height_target_.reset();
  }
}

control::Reference SetpointIntegrator::step(const StickCommand& sticks, double dt) {
  if (!std::isfinite(dt) || !(dt > 0.0)) return ref_;
  const double forward = stick(sticks.forward), left = stick(sticks.left), up = stick(sticks.up);
  const double yaw_stick = stick(sticks.yaw);
  if (up != 0.0) height_target_.reset();  // the pilot takes over the height

  // Desired velocity. Horizontal: heading frame -> world, norm capped so a diagonal is no faster.
  const double c = std::cos(ref_.yaw), s = std::sin(ref_.yaw);
  Eigen::Vector2d v_xy_des =
      limits_.max_speed_xy * Eigen::Vector2d(forward * c - left * s, forward * s + left * c);
  if (const double n = v_xy_des.norm(); n > limits_.max_speed_xy) v_xy_des *= limits_.max_speed_xy / n;
  double vz_des = up >= 0.0 ? up * limits_.max_climb : up * limits_.max_descent;
  double height_error = 0.0;
  if (height_target_) {
    height_error = *height_target_ - ref_.position.z();
    const double cap = height_error > 0.0 ? limits_.max_climb : limits_.max_descent;
    vz_des = std::copysign(std::min(cap, braking_speed(limits_.max_accel_z, std::abs(height_error), dt)),
                           height_error);
  }

  // Acceleration limits, per axis group.
  Eigen::Vector2d dv_xy = v_xy_des - ref_.velocity.head<2>();
  const double max_dv_xy = limits_.max_accel_xy * dt;
  if (const double n = dv_xy.norm(); n > max_dv_xy) dv_xy *= max_dv_xy / n;
  const double max_dv_z = limits_.max_accel_z * dt;
  Eigen::Vector3d v;
  v.head<2>() = ref_.velocity.head<2>() + dv_xy;
  v.z() = ref_.velocity.z() + std::clamp(vz_des - ref_.velocity.z(), -max_dv_z, max_dv_z);

  // Brake for the walls, then integrate and clamp.
  Eigen::Vector3d p = ref_.position;
  for (int i = 0; i < 3; ++i) {
    const double accel = i < 2 ? limits_.max_accel_xy : limits_.max_accel_z;
    if (v[i] > 0.0) v[i] = std::min(v[i], braking_speed(accel, hi_[i] - p[i], dt));
    if (v[i] < 0.0) v[i] = std::max(v[i], -braking_speed(accel, p[i] - lo_[i], dt));
    p[i] += v[i] * dt;
    if (p[i] >= hi_[i]) {
      p[i] = hi_[i];
      v[i] = std::min(v[i], 0.0);
    } else if (p[i] <= lo_[i]) {
      p[i] = lo_[i];
      v[i] = std::max(v[i], 0.0);
    }
  }

  if (height_target_) {
    const double target = *height_target_;
    const bool reached = height_error >= 0.0 ? p.z() >= target : p.z() <= target;
    if (reached) {
      p.z() = target;
      v.z() = 0.0;
      height_target_.reset();
    }
  }

  ref_.position = p;
  ref_.velocity = v;
  ref_.yaw = wrap_angle(ref_.yaw + yaw_stick * limits_.max_yaw_rate * dt);
  return ref_;
}

}  // namespace pf::joystick
