#include "control/pbc_controller.hpp"

#include <algorithm>
#include <cmath>

#include "math/quaternion.hpp"

namespace pf::control {

Eigen::Quaterniond tilt_towards(const Eigen::Vector3d& force_world) {
  const double norm = force_world.norm();
  if (norm == 0.0) return Eigen::Quaterniond::Identity();
  const Eigen::Vector3d b = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d axis = b.cross(force_world);
  const double w = b.dot(force_world) + norm;
  // Near straight down both parts vanish together; below this the direction of `axis` is noise.
  if (w <= 1e-12 * norm && axis.norm() <= 1e-9 * norm) return Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0);
  return Eigen::Quaterniond(w, axis.x(), axis.y(), axis.z()).normalized();
}

Eigen::Quaterniond desired_attitude(const Eigen::Vector3d& force_world, double yaw) {
  if (yaw == 0.0) return tilt_towards(force_world);
  const Eigen::Quaterniond heading = math::yaw_rotation(yaw);
  return (heading * tilt_towards(heading.conjugate() * force_world)).normalized();
}

PbcController::PbcController(const PbcConfig& config) : config_(config) {}

void PbcController::reset() {
  position_ = PositionLoopOutput{};
  have_previous_ = false;
}

Eigen::Vector3d PbcController::limit_force(const Eigen::Vector3d& force_world) const {
  const PbcLimits& l = config_.limits;
  Eigen::Vector3d f = force_world;
  if (std::isfinite(l.max_tilt_rad) && l.max_tilt_rad < M_PI) {
    const Eigen::Vector2d horizontal = f.head<2>();
    const double h = horizontal.norm();
    const double tilt = std::atan2(h, f.z());
    if (tilt > l.max_tilt_rad) {
      // Keep the vertical component (altitude authority) when it points up; otherwise keep the
      // magnitude and rotate the force up to the tilt limit.
      const Eigen::Vector2d dir = h > 0.0 ? Eigen::Vector2d(horizontal / h) : Eigen::Vector2d::Zero();
      if (f.z() > 0.0) {
        f.head<2>() = dir * (f.z() * std::tan(l.max_tilt_rad));
      } else {
        const double n = f.norm();
        f.head<2>() = dir * (n * std::sin(l.max_tilt_rad));
        f.z() = n * std::cos(l.max_tilt_rad);
      }
    }
  }
  const double n = f.norm();
  if (n > l.max_thrust_n) f *= l.max_thrust_n / n;
  return f;
}

const PositionLoopOutput& PbcController::update_position(const Eigen::Vector3d& position,
                                                         const Eigen::Vector3d& velocity,
                                                         const Reference& reference, double t) {
  const auto& g = config_.gains;
  position_.position_error = position - reference.position;
  position_.velocity_error = velocity - reference.velocity;
  // F_u = -m gbar - K_pt (p - p_d) - K_vt (v - v_d), with gbar = (0, 0, -g).
  Eigen::Vector3d force = Eigen::Vector3d(0.0, 0.0, config_.mass_kg * config_.gravity) -
                          g.k_pt.cwiseProduct(position_.position_error) -
                          g.k_vt.cwiseProduct(position_.velocity_error);
  if (config_.limits.enabled) force = limit_force(force);
  position_.force_world = force;
  position_.q_desired = desired_attitude(force, reference.yaw);
  position_.thrust = force.norm();

  const Eigen::Vector3d rotation = math::rotation_vector(math::short_way(position_.q_desired));
  if (config_.omega_desired == OmegaDesired::Derivative && have_previous_ && t > previous_t_) {
    position_.omega_desired = (rotation - previous_rotation_vector_) / (t - previous_t_);
  } else {
    position_.omega_desired.setZero();
  }
  previous_rotation_vector_ = rotation;
  previous_t_ = t;
  have_previous_ = true;
  return position_;
}

void PbcController::attitude_law(const Eigen::Quaterniond& q_desired, const Eigen::Vector3d& omega_desired,
                                 const Eigen::Quaterniond& q, const Eigen::Vector3d& omega_body,
                                 AttitudeLoopOutput& out) const {
  const auto& g = config_.gains;
  // Error order matters: q (x) q_d* stabilises; q_d (x) q* is sign-inverted (PAPER.md, fact 2).
  Eigen::Quaterniond q_error = q * q_desired.conjugate();
  if (config_.short_way) q_error = math::short_way(q_error);
  const Eigen::Vector3d ln_error = math::quat_log(q_error);
  out.attitude_error = 2.0 * ln_error;
  const Eigen::Vector3d tau_u =
      -2.0 * g.k_pr.cwiseProduct(ln_error) - g.k_vr.cwiseProduct(omega_body - omega_desired);
  const Eigen::Vector3d j_omega = config_.inertia_diag.cwiseProduct(omega_body);
  out.torque_body = tau_u + omega_body.cross(j_omega);
}

void PbcController::apply_output_limits(AttitudeLoopOutput& out) const {
  if (!config_.limits.enabled) return;
  const PbcLimits& l = config_.limits;
  out.thrust = std::clamp(out.thrust, l.min_thrust_n, l.max_thrust_n);
  for (int i = 0; i < 3; ++i)
    out.torque_body[i] = std::clamp(out.torque_body[i], -l.max_torque_nm, l.max_torque_nm);
}

AttitudeLoopOutput PbcController::update_attitude(const Eigen::Quaterniond& q,
                                                  const Eigen::Vector3d& omega_body) const {
  AttitudeLoopOutput out;
  attitude_law(position_.q_desired, position_.omega_desired, q, omega_body, out);
  out.thrust = position_.thrust;
  if (config_.thrust_law == ThrustLaw::BodyZProjection) {
    out.thrust = std::max(0.0, position_.force_world.dot(q * Eigen::Vector3d::UnitZ()));
  }
  apply_output_limits(out);
  return out;
}

AttitudeLoopOutput PbcController::attitude_towards(const Eigen::Quaterniond& q_desired, double thrust,
                                                   const Eigen::Quaterniond& q,
                                                   const Eigen::Vector3d& omega_body) const {
  AttitudeLoopOutput out;
  attitude_law(q_desired, Eigen::Vector3d::Zero(), q, omega_body, out);
  out.thrust = thrust;
  apply_output_limits(out);
  return out;
}

}  // namespace pf::control
