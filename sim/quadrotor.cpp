#include "sim/quadrotor.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace pf::sim {
namespace {

struct Derivative {
  Eigen::Vector3d dp, dv;
  Eigen::Vector4d dq;  // (w, x, y, z)
  Eigen::Vector3d domega;
};

Eigen::Vector4d coeffs_wxyz(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
Eigen::Quaterniond from_wxyz(const Eigen::Vector4d& c) { return Eigen::Quaterniond(c[0], c[1], c[2], c[3]); }

Derivative derivative(const Eigen::Vector3d& v, const Eigen::Vector4d& qc, const Eigen::Vector3d& omega,
                      const ActuatorInput& u, const QuadrotorParams& p) {
  const Eigen::Quaterniond q = from_wxyz(qc);
  Derivative d;
  d.dp = v;
  // The RK4 stages see slightly non-unit q; rotating with the unnormalised q would scale the force
  // by |q|^2, so rotate with its normalised copy.
  d.dv = q.normalized() * Eigen::Vector3d(0.0, 0.0, u.thrust) / p.mass_kg + Eigen::Vector3d(0.0, 0.0, -p.gravity);
  const Eigen::Quaterniond dq = q * Eigen::Quaterniond(0.0, omega.x(), omega.y(), omega.z());
  d.dq = 0.5 * coeffs_wxyz(dq);
  const Eigen::Vector3d j_omega = p.inertia_diag.cwiseProduct(omega);
  d.domega = (u.torque_body - omega.cross(j_omega)).cwiseQuotient(p.inertia_diag);
  return d;
}

}  // namespace

ActuatorInput saturate(const ActuatorInput& input, const ActuatorLimits& limits) {
  if (!limits.enabled) return input;
  ActuatorInput out;
  out.thrust = std::clamp(input.thrust, 0.0, limits.max_thrust_n);
  for (int i = 0; i < 3; ++i) {
    out.torque_body[i] = std::clamp(input.torque_body[i], -limits.max_torque_nm, limits.max_torque_nm);
  }
  return out;
}

Eigen::Vector3d specific_force_body(const ActuatorInput& input, const QuadrotorParams& params) {
  return {0.0, 0.0, input.thrust / params.mass_kg};
}

RigidBodyState rk4_step(const RigidBodyState& s, const ActuatorInput& u, const QuadrotorParams& p, double dt) {
  const Eigen::Vector4d q0 = coeffs_wxyz(s.orientation);
  const Derivative k1 = derivative(s.velocity, q0, s.omega_body, u, p);
  const Derivative k2 = derivative(s.velocity + 0.5 * dt * k1.dv, q0 + 0.5 * dt * k1.dq,
                                   s.omega_body + 0.5 * dt * k1.domega, u, p);
  const Derivative k3 = derivative(s.velocity + 0.5 * dt * k2.dv, q0 + 0.5 * dt * k2.dq,
                                   s.omega_body + 0.5 * dt * k2.domega, u, p);
  const Derivative k4 =
      derivative(s.velocity + dt * k3.dv, q0 + dt * k3.dq, s.omega_body + dt * k3.domega, u, p);
  RigidBodyState n;
  n.position = s.position + dt / 6.0 * (k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp);
  n.velocity = s.velocity + dt / 6.0 * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
  n.orientation = from_wxyz(q0 + dt / 6.0 * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq)).normalized();
  n.omega_body = s.omega_body + dt / 6.0 * (k1.domega + 2.0 * k2.domega + 2.0 * k3.domega + k4.domega);
  return n;
}

std::string divergence_reason(const RigidBodyState& s) {
  const bool finite = s.position.allFinite() && s.velocity.allFinite() && s.omega_body.allFinite() &&
                      s.orientation.coeffs().allFinite();
  if (!finite) return "state is not finite";
  if (s.position.norm() > 100.0) return "position left the 100 m envelope";
  if (s.velocity.norm() > 100.0) return "speed exceeds 100 m/s";
  // The paper's omega_d = d/dt(2 ln q_d) turns a set-point step into a rate spike of thousands of
  // rad/s that the law damps within a millisecond: only a far larger rate means divergence.
  if (s.omega_body.norm() > 1e5) return "body rate exceeds 1e5 rad/s";
  return {};
}

}  // namespace pf::sim
