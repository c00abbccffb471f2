#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "control/pbc_controller.hpp"
#include "math/quaternion.hpp"

using namespace pf::control;
using Eigen::Quaterniond;
using Eigen::Vector3d;

TEST(DesiredAttitude, BodyZAlignsWithForceForAnyForce) {
  std::mt19937 gen(3);
  std::normal_distribution<double> n(0.0, 5.0);
  for (int i = 0; i < 2000; ++i) {
    const Vector3d f(n(gen), n(gen), n(gen));
    const Quaterniond q = tilt_towards(f);
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    EXPECT_LT((q * Vector3d::UnitZ() - f.normalized()).norm(), 1e-9) << f.transpose();
  }
}

TEST(DesiredAttitude, NearlyStraightDownStillAligns) {
  for (double lateral : {1e-3, 1e-7, 1e-10}) {
    const Vector3d f(lateral, -lateral, -3.0);
    EXPECT_LT((tilt_towards(f) * Vector3d::UnitZ() - f.normalized()).norm(), 1e-6) << lateral;
  }
}

TEST(DesiredAttitude, StraightDownIsHalfTurnAboutBodyX) {
  const Quaterniond q = tilt_towards(Vector3d(0, 0, -4.0));
  EXPECT_NEAR(q.w(), 0.0, 1e-15);
  EXPECT_NEAR(q.x(), 1.0, 1e-15);
  EXPECT_LT((q * Vector3d::UnitZ() - Vector3d(0, 0, -1)).norm(), 1e-12);
}

TEST(DesiredAttitude, ZeroForceIsIdentity) {
  EXPECT_EQ(tilt_towards(Vector3d::Zero()).coeffs(), Quaterniond::Identity().coeffs());
}

TEST(DesiredAttitude, YawComposesWithTiltAndZeroYawIsThePaper) {
  const Vector3d f(1.0, -2.0, 4.0);
  EXPECT_EQ(desired_attitude(f, 0.0).coeffs(), tilt_towards(f).coeffs());
  for (double yaw : {0.5, -2.0, 3.0}) {
    const Quaterniond q = desired_attitude(f, yaw);
    EXPECT_LT((q * Vector3d::UnitZ() - f.normalized()).norm(), 1e-12);
    // Level flight: the heading is exactly the yaw.
    const Quaterniond level = desired_attitude(Vector3d(0, 0, 4.0), yaw);
    const Vector3d x_world = level * Vector3d::UnitX();
    EXPECT_NEAR(std::atan2(x_world.y(), x_world.x()), yaw, 1e-12);
  }
}

TEST(PbcLaw, HoverEquilibrium) {
  PbcConfig c;
  PbcController ctrl(c);
  Reference ref;
  ref.position = Vector3d(1, 2, 3);
  const auto& pos = ctrl.update_position(ref.position, Vector3d::Zero(), ref, 0.0);
  EXPECT_NEAR(pos.thrust, c.mass_kg * c.gravity, 1e-12);
  EXPECT_LT(pos.force_world.head<2>().norm(), 1e-15);
  const auto att = ctrl.update_attitude(Quaterniond::Identity(), Vector3d::Zero());
  EXPECT_NEAR(att.thrust, c.mass_kg * c.gravity, 1e-12);
  EXPECT_LT(att.torque_body.norm(), 1e-15);
}

TEST(PbcLaw, QuaternionAndItsNegativeGiveTheSameTorque) {
  PbcController ctrl(PbcConfig{});
  Reference ref;
  ref.position = Vector3d(0.5, -0.3, 1.0);
  ctrl.update_position(Vector3d::Zero(), Vector3d(0.1, 0, 0), ref, 0.0);
  const Quaterniond q = Quaterniond(0.9, 0.2, -0.3, 0.1).normalized();
  const Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  const Vector3d omega(0.3, -1.0, 0.2);
  const auto a = ctrl.update_attitude(q, omega);
  const auto b = ctrl.update_attitude(minus_q, omega);
  EXPECT_LT((a.torque_body - b.torque_body).norm(), 1e-12);
}

TEST(PbcLaw, WithoutShortWayTheNegativeUnwinds) {
  PbcConfig c;
  c.short_way = false;
  PbcController ctrl(c);
  ctrl.update_position(Vector3d::Zero(), Vector3d::Zero(), Reference{Vector3d::Zero(), Vector3d::Zero(), 0.0}, 0.0);
  const Quaterniond q(Eigen::AngleAxisd(0.2, Vector3d::UnitX()));
  const Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  // Same attitude, opposite torque direction: the long way round.
  EXPECT_LT(ctrl.update_attitude(q, Vector3d::Zero()).torque_body.x(), 0.0);
  EXPECT_GT(ctrl.update_attitude(minus_q, Vector3d::Zero()).torque_body.x(), 0.0);
}

TEST(PbcLaw, TorqueRestoresTowardsDesiredAttitude) {
  PbcController ctrl(PbcConfig{});
  ctrl.update_position(Vector3d::Zero(), Vector3d::Zero(), Reference{}, 0.0);  // q_d = identity
  const auto out = ctrl.update_attitude(Quaterniond(Eigen::AngleAxisd(0.1, Vector3d::UnitY())), Vector3d::Zero());
  EXPECT_NEAR(out.torque_body.y(), -2.0 * 50.0 * 0.05, 1e-9);  // -2 K_pr ln q_e, ln q_e = 0.05
}

TEST(PbcLaw, OmegaDesiredIsTheDerivativeOfTwoLnQd) {
  PbcController ctrl(PbcConfig{});
  Reference ref;
  ctrl.update_position(Vector3d::Zero(), Vector3d::Zero(), ref, 0.0);
  EXPECT_EQ(ctrl.position_output().omega_desired, Vector3d::Zero());
  ref.position = Vector3d(0.1, 0, 0);
  const auto& out = ctrl.update_position(Vector3d::Zero(), Vector3d::Zero(), ref, 0.01);
  const Vector3d expected = pf::math::rotation_vector(out.q_desired) / 0.01;
  EXPECT_LT((out.omega_desired - expected).norm(), 1e-9);
  EXPECT_GT(out.omega_desired.norm(), 0.0);
}

TEST(PbcLaw, LimitsBoundThrustTiltAndTorque) {
  PbcConfig c;
  c.limits = {true, 0.0, 8.0, 30.0 * std::numbers::pi / 180.0, 0.2};
  PbcController ctrl(c);
  Reference ref;
  ref.position = Vector3d(10, 0, 5);  // a huge step asks for far more than the limits
  const auto& pos = ctrl.update_position(Vector3d::Zero(), Vector3d::Zero(), ref, 0.0);
  EXPECT_LE(pos.thrust, 8.0 + 1e-12);
  EXPECT_LE(pf::math::tilt_angle(pos.q_desired), 30.0 * std::numbers::pi / 180.0 + 1e-9);
  const auto att = ctrl.update_attitude(Quaterniond::Identity(), Vector3d::Zero());
  EXPECT_LE(att.torque_body.cwiseAbs().maxCoeff(), 0.2 + 1e-15);
  EXPECT_LE(att.thrust, 8.0);
}

TEST(PbcLaw, DownwardForceWithTiltLimitStillPushesUp) {
  PbcConfig c;
  c.limits.enabled = true;
  c.limits.max_tilt_rad = 45.0 * std::numbers::pi / 180.0;
  PbcController ctrl(c);
  Reference ref;
  ref.position = Vector3d(0, 0, -10);  // asks for a downward force
  const auto& pos = ctrl.update_position(Vector3d::Zero(), Vector3d::Zero(), ref, 0.0);
  EXPECT_GT(pos.force_world.z(), 0.0);
  EXPECT_LE(pf::math::tilt_angle(pos.q_desired), 45.0 * std::numbers::pi / 180.0 + 1e-9);
}

TEST(PbcLaw, BodyZProjectionCutsThrustWhenTiltedAway) {
  PbcConfig c;
  c.thrust_law = ThrustLaw::BodyZProjection;
  PbcController ctrl(c);
  ctrl.update_position(Vector3d::Zero(), Vector3d::Zero(), Reference{}, 0.0);
  const auto level = ctrl.update_attitude(Quaterniond::Identity(), Vector3d::Zero());
  const auto upside_down = ctrl.update_attitude(Quaterniond(0, 1, 0, 0), Vector3d::Zero());
  EXPECT_NEAR(level.thrust, c.mass_kg * c.gravity, 1e-12);
  EXPECT_EQ(upside_down.thrust, 0.0);
}
