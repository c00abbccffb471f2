// The frame maps and the airframe normalisation of pf-px4-bridge (common/px4), against
// fixtures worked out by hand from PX4's conventions (BRIDGES.md 1.8, 2).
#include <gtest/gtest.h>

#include <cmath>

#include "px4/airframe.hpp"
#include "px4/frames.hpp"
#include "px4/state_conversion.hpp"

namespace pf::px4 {
namespace {

Eigen::Quaterniond yaw_about_z(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

void expect_same_rotation(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double tol = 1e-12) {
  // q and -q are the same rotation.
  EXPECT_NEAR(std::abs(a.dot(b)), 1.0, tol) << a.coeffs().transpose() << " vs " << b.coeffs().transpose();
}

TEST(Px4Frames, WorldVectorsSwapNorthEastAndFlipUp) {
  EXPECT_EQ(enu_to_ned({1.0, 2.0, 3.0}), Eigen::Vector3d(2.0, 1.0, -3.0));
  EXPECT_EQ(ned_to_enu(enu_to_ned({-0.25, 7.5, 1e-9})), Eigen::Vector3d(-0.25, 7.5, 1e-9));
}

TEST(Px4Frames, BodyVectorsFlipRightAndDown) {
  EXPECT_EQ(flu_to_frd({1.0, 2.0, 3.0}), Eigen::Vector3d(1.0, -2.0, -3.0));
  EXPECT_EQ(frd_to_flu(flu_to_frd({0.1, -0.2, 0.3})), Eigen::Vector3d(0.1, -0.2, 0.3));
}

TEST(Px4Frames, LevelNoseNorthIsIdentityInNed) {
  // 90 deg yaw in ENU: body x (forward) points north. In NED, nose north is yaw 0.
  const Eigen::Quaterniond ned = attitude_enu_flu_to_ned_frd(yaw_about_z(M_PI / 2));
  expect_same_rotation(ned, Eigen::Quaterniond::Identity());
  EXPECT_NEAR(yaw_enu_to_ned(M_PI / 2), 0.0, 1e-15);
}

TEST(Px4Frames, LevelNoseEastIsYaw90InNed) {
  const Eigen::Quaterniond ned = attitude_enu_flu_to_ned_frd(Eigen::Quaterniond::Identity());
  // NED yaw is about z down: +90 deg turns north into east.
  expect_same_rotation(ned, yaw_about_z(M_PI / 2));
  EXPECT_NEAR(yaw_enu_to_ned(0.0), M_PI / 2, 1e-15);
}

TEST(Px4Frames, AttitudeMapsEveryVectorConsistently) {
  // For any attitude, rotating a body vector and then changing frames must equal changing frames
  // and then rotating with the converted attitude.
  const Eigen::Quaterniond q_enu = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                                      Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                                                      Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond q_ned = attitude_enu_flu_to_ned_frd(q_enu);
  EXPECT_NEAR(q_ned.norm(), 1.0, 1e-12);
  for (const Eigen::Vector3d& v_flu :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0.3, -2, 5)}) {
    const Eigen::Vector3d via_enu = enu_to_ned(q_enu * v_flu);
    const Eigen::Vector3d via_ned = q_ned * flu_to_frd(v_flu);
    EXPECT_LT((via_enu - via_ned).norm(), 1e-12);
  }
  expect_same_rotation(attitude_ned_frd_to_enu_flu(q_ned), q_enu);
}

TEST(Px4Frames, YawWrapsIntoHalfOpenInterval) {
  EXPECT_NEAR(yaw_enu_to_ned(-M_PI / 2), M_PI, 1e-12);
  EXPECT_NEAR(yaw_ned_to_enu(yaw_enu_to_ned(2.5)), 2.5, 1e-12);
}

QuadXAirframe quad() { return {0.18, 2.5, 0.016}; }

TEST(Px4Airframe, PositiveBodyZForceIsNegativeThrustZ) {
  const auto s = normalise(quad(), 5.0, Eigen::Vector3d::Zero());
  EXPECT_FLOAT_EQ(s.thrust_frd.z(), -0.5f);  // 5 N / (4 x 2.5 N)
  EXPECT_EQ(s.thrust_frd.x(), 0.0f);
  EXPECT_EQ(s.thrust_frd.y(), 0.0f);
  EXPECT_FALSE(s.clamped);
}

TEST(Px4Airframe, TorqueSignsAndScalesFollowFrd) {
  // Roll about FLU x is roll about FRD x; pitch and yaw flip.
  const auto s = normalise(quad(), 0.0, {0.09, 0.045, 0.02});
  EXPECT_FLOAT_EQ(s.torque_frd.x(), 0.09f / (2 * 0.18 * 2.5));
  EXPECT_FLOAT_EQ(s.torque_frd.y(), -0.045f / (2 * 0.18 * 2.5));
  EXPECT_FLOAT_EQ(s.torque_frd.z(), -0.02f / (4 * 0.016 * 2.5));
}

TEST(Px4Airframe, ClampsToPx4Range) {
  const auto up = normalise(quad(), 50.0, {5.0, -5.0, 0.0});
  EXPECT_TRUE(up.clamped);
  EXPECT_EQ(up.thrust_frd.z(), -1.0f);
  EXPECT_EQ(up.torque_frd.x(), 1.0f);
  EXPECT_EQ(up.torque_frd.y(), 1.0f);
  const auto down = normalise(quad(), -3.0, Eigen::Vector3d::Zero());  // a quad cannot push down
  EXPECT_TRUE(down.clamped);
  EXPECT_EQ(down.thrust_frd.z(), 0.0f);
}

TEST(Px4Airframe, RefusesNonPositiveConstantsNamingTheKey) {
  EXPECT_EQ(airframe_error(quad()), "");
  EXPECT_NE(airframe_error({0.0, 2.5, 0.016}).find("arm_length_m"), std::string::npos);
  EXPECT_NE(airframe_error({0.18, -1.0, 0.016}).find("max_thrust_per_rotor_n"), std::string::npos);
  EXPECT_NE(airframe_error({0.18, 2.5, NAN}).find("yaw_moment_ratio_m"), std::string::npos);
}

TEST(Px4Airframe, HoverCheck) {
  EXPECT_NEAR(hover_throttle(quad(), 0.4306, 9.81), 0.4306 * 9.81 / 10.0, 1e-12);
  EXPECT_EQ(hover_check(quad(), 0.4306, 9.81), "");
  EXPECT_NE(hover_check({0.18, 1.0, 0.016}, 0.4306, 9.81).find("cannot hover"), std::string::npos);
  EXPECT_NE(hover_check({0.18, 100.0, 0.016}, 0.4306, 9.81).find("implausibly low"), std::string::npos);
}

TEST(Px4StateConversion, OdometryBecomesAnEnuFluImuSample) {
  OdometryToImu convert(9.81);
  Px4Odometry o;
  o.timestamp_sample_us = 1'000'000;
  const Eigen::Quaterniond q_ned = Eigen::Quaterniond::Identity();  // nose north, level
  o.q_frd_to_ned = {static_cast<float>(q_ned.w()), 0.0f, 0.0f, 0.0f};
  o.angular_velocity_frd = {0.1f, 0.2f, 0.3f};
  o.velocity_ned = {0.0f, 0.0f, 0.0f};
  auto imu = convert.convert(o);
  ASSERT_TRUE(imu);
  EXPECT_EQ(imu->stamp_ns, 1'000'000'000ull);
  expect_same_rotation(imu->orientation, yaw_about_z(M_PI / 2), 1e-7);
  EXPECT_NEAR(imu->omega_body.x(), 0.1, 1e-7);
  EXPECT_NEAR(imu->omega_body.y(), -0.2, 1e-7);
  EXPECT_NEAR(imu->omega_body.z(), -0.3, 1e-7);
  EXPECT_NEAR(imu->accel_body.z(), 9.81, 1e-9);  // at rest an accelerometer reads +g up
  // Then climbing faster: 1 m/s up in NED (-z) over 0.1 s adds 10 m/s^2 of specific force.
  o.timestamp_sample_us += 100'000;
  o.velocity_ned = {0.0f, 0.0f, -1.0f};
  imu = convert.convert(o);
  ASSERT_TRUE(imu);
  EXPECT_NEAR(imu->accel_body.z(), 19.81, 1e-6);
}

TEST(Px4StateConversion, UnknownAttitudeGivesNoSample) {
  OdometryToImu convert(9.81);
  Px4Odometry o;
  o.q_frd_to_ned = {NAN, 0.0f, 0.0f, 0.0f};
  EXPECT_FALSE(convert.convert(o));
}

TEST(Px4StateConversion, PoseBecomesNedVisualOdometryWithNaNForUnknowns) {
  const auto v =
      pose_to_visual_odometry(2'000'000'123ull, {1.0, 2.0, 3.0}, yaw_about_z(M_PI / 2), {0.5, 0.0, -0.1});
  EXPECT_EQ(v.timestamp_sample_us, 2'000'000ull);
  EXPECT_FLOAT_EQ(v.position_ned[0], 2.0f);
  EXPECT_FLOAT_EQ(v.position_ned[1], 1.0f);
  EXPECT_FLOAT_EQ(v.position_ned[2], -3.0f);
  EXPECT_NEAR(std::abs(v.q[0]), 1.0f, 1e-6f);  // nose north: identity in NED
  const float norm = std::sqrt(v.q[0] * v.q[0] + v.q[1] * v.q[1] + v.q[2] * v.q[2] + v.q[3] * v.q[3]);
  EXPECT_NEAR(norm, 1.0f, 1e-6f);
  EXPECT_FLOAT_EQ(v.velocity_ned[1], 0.5f);
  EXPECT_FLOAT_EQ(v.velocity_ned[2], 0.1f);
  EXPECT_TRUE(std::isnan(v.angular_velocity_frd[0]));
  EXPECT_TRUE(std::isnan(v.position_variance[2]));
}

}  // namespace
}  // namespace pf::px4
