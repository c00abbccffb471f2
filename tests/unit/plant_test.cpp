#include "sim/plant.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "math/quaternion.hpp"
#include "mission/mission.hpp"
#include "sim/closed_loop.hpp"

using namespace pf;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

constexpr double kDt = 2.5e-4;  // the paper's 4 kHz attitude period

sim::PlantConfig config_with_ground(bool enabled = true, double height_m = 0.0) {
  sim::PlantConfig c;
  c.ground.enabled = enabled;
  c.ground.height_m = height_m;
  return c;
}

double weight(const sim::PlantConfig& c) { return c.vehicle.mass_kg * c.vehicle.gravity; }

// Bit-for-bit: EXPECT_EQ on Eigen vectors compares every coefficient exactly.
void expect_identical(const sim::RigidBodyState& a, const sim::RigidBodyState& b, const std::string& where) {
  EXPECT_EQ(a.position, b.position) << where;
  EXPECT_EQ(a.velocity, b.velocity) << where;
  EXPECT_EQ(a.orientation.coeffs(), b.orientation.coeffs()) << where;
  EXPECT_EQ(a.omega_body, b.omega_body) << where;
}

// Climbs, rolls and yaws with a time-varying command; starts below weight so a plant without a
// ground sinks beneath z = 0 first.
sim::ActuatorInput climbing_tilting_input(int k, double weight_n) {
  const double t = k * kDt;
  sim::ActuatorInput u;
  u.thrust = (k < 200 ? 0.5 : 1.3 + 0.2 * std::sin(40.0 * t)) * weight_n;
  u.torque_body = Vector3d(2e-4 * std::sin(30.0 * t), -1e-4 * std::cos(20.0 * t), 5e-5);
  return u;
}

}  // namespace

TEST(Plant, RestsOnTheGroundWithZeroThrust) {
  const sim::RigidBodyState initial;
  sim::Plant plant(config_with_ground(), initial);
  ASSERT_TRUE(plant.on_ground());
  for (int k = 0; k < 4000; ++k) {
    const auto report = plant.step({}, kDt);
    EXPECT_FALSE(report.lifted_off);
    EXPECT_FALSE(report.touched_down);
  }
  expect_identical(plant.state(), initial, "after 1 s");
  EXPECT_TRUE(plant.on_ground());
  EXPECT_EQ(plant.touchdowns(), 0u);
  EXPECT_FALSE(plant.diverged());
}

TEST(Plant, RestsOnTheGroundWithThrustBelowWeightAndIgnoresTorque) {
  const auto c = config_with_ground();
  sim::RigidBodyState initial;
  initial.position = Vector3d(1.0, -2.0, 0.0);
  initial.orientation = Quaterniond(Eigen::AngleAxisd(0.7, Vector3d::UnitZ()));
  sim::Plant plant(c, initial);
  for (int k = 0; k < 4000; ++k) plant.step({0.99 * weight(c), Vector3d(1e-3, -1e-3, 1e-3)}, kDt);
  expect_identical(plant.state(), initial, "after 1 s");
  EXPECT_TRUE(plant.on_ground());
}

TEST(Plant, ThrustExactlyAtWeightStillRests) {
  const auto c = config_with_ground();
  sim::Plant plant(c, {});
  for (int k = 0; k < 100; ++k) plant.step({weight(c), Vector3d::Zero()}, kDt);
  EXPECT_TRUE(plant.on_ground());
  EXPECT_EQ(plant.state().position, Vector3d::Zero());
}

TEST(Plant, LiftsOffOnceThrustExceedsWeightExactlyAsWithoutAGround) {
  const auto c = config_with_ground();
  const sim::RigidBodyState initial;
  sim::Plant plant(c, initial);
  for (int k = 0; k < 100; ++k) EXPECT_FALSE(plant.step({0.5 * weight(c), Vector3d::Zero()}, kDt).lifted_off);
  const sim::ActuatorInput climb{1.2 * weight(c), Vector3d(1e-4, 0.0, 0.0)};
  const auto report = plant.step(climb, kDt);
  EXPECT_TRUE(report.lifted_off);
  EXPECT_FALSE(report.touched_down);
  EXPECT_FALSE(plant.on_ground());
  EXPECT_GT(plant.state().position.z(), 0.0);
  // No nudge at lift-off: the first airborne step starts from the resting state as it is.
  expect_identical(plant.state(), sim::rk4_step(initial, climb, c.vehicle, kDt), "first airborne step");
  EXPECT_FALSE(plant.step(climb, kDt).lifted_off);  // reported once
}

TEST(Plant, FreeFallFromTwoMetresLandsAtSqrt2ghAndThenRests) {
  const double ground = 0.5;
  const auto c = config_with_ground(true, ground);
  sim::RigidBodyState initial;
  initial.position = Vector3d(0.3, 0.4, ground + 2.0);
  initial.orientation = Quaterniond(Eigen::AngleAxisd(0.2, Vector3d::UnitY()));
  sim::Plant plant(c, initial);
  ASSERT_FALSE(plant.on_ground());
  const double dt = 1e-4;
  sim::StepReport landing;
  int k = 0;
  for (; k < 20000 && !landing.touched_down; ++k) landing = plant.step({}, dt);
  ASSERT_TRUE(landing.touched_down);
  const double expected = std::sqrt(2.0 * c.vehicle.gravity * 2.0);
  EXPECT_NEAR(landing.touchdown_speed_mps, expected, 0.01 * expected);
  EXPECT_NEAR(k * dt, std::sqrt(2.0 * 2.0 / c.vehicle.gravity), 2 * dt);
  EXPECT_EQ(plant.touchdowns(), 1u);
  EXPECT_EQ(plant.last_touchdown_speed_mps(), landing.touchdown_speed_mps);
  EXPECT_EQ(plant.max_touchdown_speed_mps(), landing.touchdown_speed_mps);
  EXPECT_TRUE(plant.on_ground());

  const sim::RigidBodyState landed = plant.state();
  EXPECT_EQ(landed.position, Vector3d(0.3, 0.4, ground));
  EXPECT_EQ(landed.velocity, Vector3d::Zero());
  EXPECT_EQ(landed.omega_body, Vector3d::Zero());
  EXPECT_EQ(landed.orientation.coeffs(), initial.orientation.coeffs());  // no tipping
  for (int i = 0; i < 10000; ++i) EXPECT_FALSE(plant.step({}, dt).touched_down);
  expect_identical(plant.state(), landed, "1 s after landing");
  EXPECT_EQ(plant.touchdowns(), 1u);
}

TEST(Plant, TiltedVehicleStaysWhileTheVerticalThrustIsBelowWeight) {
  const auto c = config_with_ground();
  sim::RigidBodyState initial;
  initial.orientation =
      Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 3.0, Vector3d::UnitX()));  // cos = 1/2
  sim::Plant plant(c, initial);
  ASSERT_TRUE(plant.on_ground());
  // 1.8 m g along body z is 0.9 m g vertically: more than the weight, yet it must not slide off.
  for (int k = 0; k < 4000; ++k)
    EXPECT_FALSE(plant.step({1.8 * weight(c), Vector3d::Zero()}, kDt).lifted_off);
  expect_identical(plant.state(), initial, "after 1 s");
  EXPECT_TRUE(plant.step({2.2 * weight(c), Vector3d::Zero()}, kDt).lifted_off);
  EXPECT_GT(plant.state().position.z(), 0.0);
  EXPECT_LT(plant.state().position.y(), 0.0);  // body z rolled about +x points towards -y
}

TEST(Plant, SaturatesTheInputAndReportsWhatItApplied) {
  sim::PlantConfig c = config_with_ground(false);
  c.limits = {true, 5.0, 0.01};
  sim::RigidBodyState initial;
  initial.position = Vector3d(0.0, 0.0, 1.0);
  sim::Plant plant(c, initial);
  EXPECT_EQ(plant.applied().thrust, 0.0);
  EXPECT_EQ(plant.applied().torque_body, Vector3d::Zero());
  const sim::ActuatorInput wanted{12.0, Vector3d(0.5, -0.5, 0.004)};
  plant.step(wanted, kDt);
  EXPECT_EQ(plant.applied().thrust, 5.0);
  EXPECT_EQ(plant.applied().torque_body, Vector3d(0.01, -0.01, 0.004));
  const sim::ActuatorInput saturated{5.0, Vector3d(0.01, -0.01, 0.004)};
  expect_identical(plant.state(), sim::rk4_step(initial, saturated, c.vehicle, kDt), "saturated step");
  plant.step({-1.0, Vector3d::Zero()}, kDt);
  EXPECT_EQ(plant.applied().thrust, 0.0);  // rotors do not pull down
}

TEST(Plant, FourSubstepsEqualFourRk4StepsOfAQuarter) {
  sim::PlantConfig c = config_with_ground();
  c.substeps = 4;
  sim::RigidBodyState s;
  s.position = Vector3d(0.0, 0.0, 1.0);
  sim::Plant plant(c, s);
  for (int k = 0; k < 200; ++k) {
    const auto u = climbing_tilting_input(k + 200, weight(c));
    plant.step(u, kDt);
    for (int i = 0; i < 4; ++i) s = sim::rk4_step(s, u, c.vehicle, kDt / 4.0);
  }
  expect_identical(plant.state(), s, "after 200 steps");
}

TEST(Plant, SubstepsAreZeroRejected) {
  sim::PlantConfig c;
  c.substeps = 0;
  EXPECT_THROW(sim::Plant(c, {}), std::invalid_argument);
}

TEST(Plant, GroundDisabledIsTheOldLoopBitForBit) {
  sim::PlantConfig c = config_with_ground(false);
  c.limits = {true, 1.4 * weight(c), 1.5e-4};
  c.substeps = 2;
  sim::RigidBodyState s;  // at rest on z = 0: without a ground it sinks at first
  sim::Plant plant(c, s);
  EXPECT_FALSE(plant.on_ground());
  double min_z = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const auto u = climbing_tilting_input(k, weight(c));
    plant.step(u, kDt);
    const sim::ActuatorInput applied = sim::saturate(u, c.limits);
    for (uint32_t i = 0; i < c.substeps; ++i) s = sim::rk4_step(s, applied, c.vehicle, kDt / c.substeps);
    expect_identical(plant.state(), s, "step " + std::to_string(k));
    min_z = std::min(min_z, s.position.z());
  }
  EXPECT_LT(min_z, -1e-3);                           // it did go through where the ground would be
  EXPECT_GT(s.velocity.z(), 0.0);                    // climbing by the end
  EXPECT_GT(math::tilt_angle(s.orientation), 1e-4);  // and tilted
  EXPECT_EQ(plant.touchdowns(), 0u);
  EXPECT_FALSE(plant.diverged());
}

TEST(Plant, GroundIsInvisibleToAFlightThatNeverGoesBelowIt) {
  // Resting at z = 0 and commanding more than the weight from step 0, like the paper's square.
  sim::PlantConfig with = config_with_ground(true);
  sim::PlantConfig without = config_with_ground(false);
  sim::Plant a(with, {}), b(without, {});
  ASSERT_TRUE(a.on_ground());
  for (int k = 0; k < 1000; ++k) {
    const auto u = climbing_tilting_input(k + 200, weight(with));
    const auto report = a.step(u, kDt);
    EXPECT_EQ(report.lifted_off, k == 0);
    b.step(u, kDt);
    expect_identical(a.state(), b.state(), "step " + std::to_string(k));
  }
  EXPECT_EQ(a.touchdowns(), 0u);
}

TEST(Plant, ReportsDivergenceAndThenFreezes) {
  sim::RigidBodyState initial;
  initial.position = Vector3d(0.0, 0.0, 1.0);
  sim::Plant plant(config_with_ground(), initial);
  const sim::ActuatorInput wild{5.0, Vector3d(1e3, 0.0, 0.0)};
  int k = 0;
  for (; k < 1000 && !plant.diverged(); ++k) plant.step(wild, 1e-3);
  ASSERT_TRUE(plant.diverged());
  EXPECT_EQ(plant.divergence_reason(), "body rate exceeds 1e5 rad/s");
  EXPECT_LT(k, 1000);
  const sim::RigidBodyState frozen = plant.state();
  const auto report = plant.step({0.0, Vector3d(-1e3, 0.0, 0.0)}, 1e-3);
  EXPECT_FALSE(report.touched_down);
  EXPECT_FALSE(report.lifted_off);
  expect_identical(plant.state(), frozen, "after divergence");
  EXPECT_EQ(plant.applied().torque_body, wild.torque_body);
  EXPECT_EQ(plant.divergence_reason(), "body rate exceeds 1e5 rad/s");
}

TEST(Plant, GentleLandingRecordsItsDescentRate) {
  const auto c = config_with_ground();
  sim::RigidBodyState initial;
  initial.position = Vector3d(0.0, 0.0, 0.05);
  initial.velocity = Vector3d(0.0, 0.0, -0.3);
  sim::Plant plant(c, initial);
  ASSERT_FALSE(plant.on_ground());
  // Hover thrust: the descent rate is held until contact.
  const sim::ActuatorInput hover{weight(c), Vector3d::Zero()};
  sim::StepReport landing;
  for (int k = 0; k < 4000 && !landing.touched_down; ++k) landing = plant.step(hover, kDt);
  ASSERT_TRUE(landing.touched_down);
  EXPECT_NEAR(landing.touchdown_speed_mps, 0.3, 1e-9);
  EXPECT_NEAR(plant.last_touchdown_speed_mps(), 0.3, 1e-9);
  EXPECT_TRUE(plant.on_ground());
  EXPECT_EQ(plant.state().position.z(), 0.0);
  for (int k = 0; k < 100; ++k) plant.step(hover, kDt);
  EXPECT_TRUE(plant.on_ground());
  EXPECT_EQ(plant.touchdowns(), 1u);
}

TEST(Plant, MaxTouchdownSpeedKeepsTheHardestLanding) {
  const auto c = config_with_ground();
  sim::RigidBodyState initial;
  initial.position = Vector3d(0.0, 0.0, 1.0);
  sim::Plant plant(c, initial);
  while (plant.touchdowns() < 1) plant.step({}, kDt);
  const double hard = plant.last_touchdown_speed_mps();
  while (plant.state().position.z() < 0.1) plant.step({2.0 * weight(c), Vector3d::Zero()}, kDt);
  while (plant.touchdowns() < 2) plant.step({0.9 * weight(c), Vector3d::Zero()}, kDt);
  EXPECT_LT(plant.last_touchdown_speed_mps(), hard);
  EXPECT_EQ(plant.max_touchdown_speed_mps(), hard);
}

TEST(Plant, RestingStartBelowThePlaneIsPutOnIt) {
  sim::RigidBodyState initial;
  initial.position = Vector3d(0.0, 0.0, -0.2);
  initial.omega_body = Vector3d(1.0, 0.0, 0.0);
  sim::Plant plant(config_with_ground(), initial);
  EXPECT_TRUE(plant.on_ground());
  EXPECT_EQ(plant.state().position.z(), 0.0);
  EXPECT_EQ(plant.state().omega_body, Vector3d::Zero());
}

TEST(Plant, ClosedLoopSquareIsIdenticalWithAndWithoutGround) {
  sim::ClosedLoopConfig c;
  c.profile = control::load_profile("paper");
  c.timing = sim::LoopTiming::from_rates(4000, 4000);
  c.duration_s = 6.0;  // past the first lateral set-point at 5 s
  const auto mission = mission::load_mission("square");
  const auto with = sim::run_closed_loop(c, mission);
  c.ground.enabled = false;
  const auto without = sim::run_closed_loop(c, mission);
  ASSERT_FALSE(with.diverged) << with.divergence_reason;
  expect_identical(with.final_state, without.final_state, "final state");
  EXPECT_EQ(with.summary.iae_true, without.summary.iae_true);
  EXPECT_EQ(with.touchdowns, 0u);
  EXPECT_EQ(with.max_touchdown_speed_mps, 0.0);
}
