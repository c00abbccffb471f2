// The passivity property of the closed loop (paper Section 4): with a fixed set-point, no noise,
// no limits and a fast loop, the storage function does not grow beyond integration error.
#include <gtest/gtest.h>

#include "control/pbc_controller.hpp"
#include "math/quaternion.hpp"
#include "sim/quadrotor.hpp"

using namespace pf;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

struct Energies {
  double max_increase = 0.0;
  double initial = 0.0;
  double final = 0.0;
};

template <class EnergyFn>
Energies fly(control::PbcConfig config, sim::RigidBodyState s, const control::Reference& ref, EnergyFn energy,
             double duration = 3.0, double dt = 1.0 / 20000.0) {
  control::PbcController ctrl(config);
  sim::QuadrotorParams plant;
  Energies e;
  e.initial = energy(s);
  double previous = e.initial;
  const int steps = static_cast<int>(duration / dt);
  for (int k = 0; k < steps; ++k) {
    ctrl.update_position(s.position, s.velocity, ref, k * dt);
    const auto cmd = ctrl.update_attitude(s.orientation, s.omega_body);
    s = sim::rk4_step(s, {cmd.thrust, cmd.torque_body}, plant, dt);
    const double h = energy(s);
    e.max_increase = std::max(e.max_increase, h - previous);
    previous = h;
  }
  e.final = previous;
  return e;
}

}  // namespace

TEST(Passivity, TranslationalStorageNeverGrows) {
  // H_d = 1/2 v^T M v + 1/2 (p - p*)^T K_pt (p - p*): vertical set-point, F_u stays vertical.
  control::PbcConfig c;
  sim::RigidBodyState s;
  s.velocity = Vector3d(0, 0, -0.8);
  control::Reference ref;
  ref.position = Vector3d(0, 0, 1.5);
  auto h = [&](const sim::RigidBodyState& x) {
    const Vector3d e = x.position - ref.position;
    return 0.5 * c.mass_kg * x.velocity.squaredNorm() + 0.5 * e.dot(c.gains.k_pt.cwiseProduct(e));
  };
  const Energies e = fly(c, s, ref, h);
  EXPECT_LT(e.max_increase, 1e-9 * e.initial);
  EXPECT_LT(e.final, 1e-3 * e.initial);
}

TEST(Passivity, RotationalStorageNeverGrows) {
  // H_d = 1/2 w^T J w + 1/2 K_pr theta^2 with theta = |2 ln q_e|. Lateral position gains are zero
  // so F_u stays vertical and q_d = identity is a fixed set-point for the attitude.
  control::PbcConfig c;
  c.gains.k_pt = Vector3d(0, 0, 5);
  c.gains.k_vt = Vector3d(0, 0, 4);
  sim::RigidBodyState s;
  s.orientation = Quaterniond(Eigen::AngleAxisd(2.5, Vector3d(1, -2, 0.5).normalized()));
  s.omega_body = Vector3d(4.0, -3.0, 6.0);
  control::Reference ref;
  auto h = [&](const sim::RigidBodyState& x) {
    const double theta = math::rotation_vector(math::short_way(x.orientation)).norm();
    return 0.5 * x.omega_body.dot(c.inertia_diag.cwiseProduct(x.omega_body)) + 0.5 * c.gains.k_pr.x() * theta * theta;
  };
  const Energies e = fly(c, s, ref, h);
  EXPECT_LT(e.max_increase, 1e-9 * e.initial);
  EXPECT_LT(e.final, 1e-6 * e.initial);
}

TEST(Passivity, CheckDetectsAnActiveController) {
  // The same storage grows when the damping sign is flipped: the check above can fail.
  control::PbcConfig c;
  c.gains.k_vt = Vector3d::Constant(-0.5);
  sim::RigidBodyState s;
  s.velocity = Vector3d(0, 0, -0.8);
  control::Reference ref;
  ref.position = Vector3d(0, 0, 1.5);
  auto h = [&](const sim::RigidBodyState& x) {
    const Vector3d e = x.position - ref.position;
    return 0.5 * c.mass_kg * x.velocity.squaredNorm() + 0.5 * e.dot(c.gains.k_pt.cwiseProduct(e));
  };
  EXPECT_GT(fly(c, s, ref, h, 1.0).max_increase, 1e-6);
}
