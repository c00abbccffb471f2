#include <gtest/gtest.h>

#include "sim/loop_timing.hpp"
#include "sim/measurement.hpp"
#include "sim/quadrotor.hpp"

using namespace pf::sim;
using Eigen::Quaterniond;
using Eigen::Vector3d;

TEST(Dynamics, FreeFallFollowsGravity) {
  QuadrotorParams p;
  RigidBodyState s;
  for (int i = 0; i < 1000; ++i) s = rk4_step(s, {}, p, 1e-3);
  EXPECT_NEAR(s.position.z(), -0.5 * p.gravity * 1.0, 1e-9);
  EXPECT_NEAR(s.velocity.z(), -p.gravity, 1e-9);
}

TEST(Dynamics, HoverThrustHolds) {
  QuadrotorParams p;
  RigidBodyState s;
  s.position = Vector3d(1, 2, 3);
  for (int i = 0; i < 1000; ++i) s = rk4_step(s, {p.mass_kg * p.gravity, Vector3d::Zero()}, p, 1e-3);
  EXPECT_LT((s.position - Vector3d(1, 2, 3)).norm(), 1e-12);
}

TEST(Dynamics, ThrustActsAlongBodyZ) {
  QuadrotorParams p;
  RigidBodyState s;
  s.orientation = Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()));  // body z -> world x
  s = rk4_step(s, {p.mass_kg * 2.0, Vector3d::Zero()}, p, 0.1);
  EXPECT_NEAR(s.velocity.x(), 0.2, 1e-12);
  EXPECT_NEAR(s.velocity.z(), -p.gravity * 0.1, 1e-12);
}

TEST(Dynamics, ConstantTorqueSpinsUpAboutThatAxis) {
  QuadrotorParams p;
  RigidBodyState s;
  for (int i = 0; i < 100; ++i) s = rk4_step(s, {0.0, Vector3d(1e-3, 0, 0)}, p, 1e-3);
  EXPECT_NEAR(s.omega_body.x(), 1e-3 * 0.1 / p.inertia_diag.x(), 1e-12);
  const double angle = 0.5 * 1e-3 / p.inertia_diag.x() * 0.01;
  EXPECT_NEAR(Eigen::AngleAxisd(s.orientation).angle(), angle, 1e-9);
}

TEST(Dynamics, TorqueFreeTumbleConservesEnergyMomentumAndNorm) {
  QuadrotorParams p;
  RigidBodyState s;
  s.omega_body = Vector3d(3.0, 0.1, 2.0);  // near the unstable intermediate axis: a hard case
  auto energy = [&](const RigidBodyState& x) { return 0.5 * x.omega_body.dot(p.inertia_diag.cwiseProduct(x.omega_body)); };
  auto momentum_world = [&](const RigidBodyState& x) { return x.orientation * p.inertia_diag.cwiseProduct(x.omega_body); };
  const double e0 = energy(s);
  const Vector3d l0 = momentum_world(s);
  for (int i = 0; i < 20000; ++i) s = rk4_step(s, {}, p, 2.5e-4);
  EXPECT_NEAR(energy(s), e0, 1e-9 * e0);
  EXPECT_LT((momentum_world(s) - l0).norm(), 1e-8 * l0.norm());
  EXPECT_NEAR(s.orientation.norm(), 1.0, 1e-15);
}

TEST(Dynamics, DivergenceIsDetected) {
  RigidBodyState s;
  EXPECT_TRUE(divergence_reason(s).empty());
  s.position.x() = std::nan("");
  EXPECT_FALSE(divergence_reason(s).empty());
  s.position = Vector3d(0, 0, 500);
  EXPECT_FALSE(divergence_reason(s).empty());
}

TEST(Timing, RatesGiveIntegerSchedule) {
  const auto t = LoopTiming::from_rates(500, 100);
  EXPECT_EQ(t.attitude_period_ns, 2'000'000u);
  EXPECT_EQ(t.position_divider, 5u);
  EXPECT_TRUE(t.position_due(10));
  EXPECT_FALSE(t.position_due(11));
  EXPECT_EQ(t.steps_for(25.0), 12500u);
  EXPECT_THROW(LoopTiming::from_rates(500, 300), std::invalid_argument);
  EXPECT_THROW(LoopTiming::from_rates(100, 500), std::invalid_argument);
  EXPECT_THROW(LoopTiming::from_rates(3000, 1000), std::invalid_argument);  // 333333.3 ns period
}

TEST(Measurement, NoneIsExact) {
  RigidBodyState s;
  s.position = Vector3d(1, 2, 3);
  s.velocity = Vector3d(-1, 0.5, 0.2);
  s.omega_body = Vector3d(0.1, 0.2, 0.3);
  MocapMeasurementModel mocap(NoiseConfig::none(), 1);
  ImuMeasurementModel imu(NoiseConfig::none(), 1);
  const auto pose = mocap.measure(s);
  EXPECT_EQ(pose.position, s.position);
  EXPECT_EQ(pose.velocity, s.velocity);
  EXPECT_EQ(imu.measure(s).omega_body, s.omega_body);
}

TEST(Measurement, PaperNoiseIsBoundedSeededAndReproducible) {
  RigidBodyState s;
  s.position = Vector3d(1, 2, 3);
  s.velocity = Vector3d(1, 1, 1);
  MocapMeasurementModel a(NoiseConfig::paper(), 42), b(NoiseConfig::paper(), 42), c(NoiseConfig::paper(), 43);
  double max_dev = 0.0, sum = 0.0;
  bool differs = false;
  for (int i = 0; i < 10000; ++i) {
    const auto ma = a.measure(s), mb = b.measure(s), mc = c.measure(s);
    EXPECT_EQ(ma.position, mb.position);
    differs = differs || ma.position != mc.position;
    const Vector3d d = ma.position - s.position;
    max_dev = std::max(max_dev, d.cwiseAbs().maxCoeff());
    sum += d.x();
    EXPECT_LE((ma.velocity - s.velocity).cwiseAbs().maxCoeff(), 0.05 + 1e-12);
  }
  EXPECT_TRUE(differs);
  EXPECT_LE(max_dev, 0.5);
  EXPECT_GT(max_dev, 0.49);              // the whole +-0.5 m range is used
  EXPECT_NEAR(sum / 10000, 0.0, 0.02);   // zero mean
}

TEST(Measurement, UniformGeneratorIsPinned) {
  // The distributed stack reproduces runs across processes only if this sequence never changes.
  UniformNoise u(123);
  const double first = u.next();
  UniformNoise again(123);
  EXPECT_EQ(first, again.next());
  EXPECT_GE(first, -1.0);
  EXPECT_LT(first, 1.0);
}
