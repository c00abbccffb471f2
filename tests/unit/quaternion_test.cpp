#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "math/quaternion.hpp"

using namespace pf::math;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {
double quat_distance(const Quaterniond& a, const Quaterniond& b) { return (a.coeffs() - b.coeffs()).norm(); }
}  // namespace

TEST(Quaternion, LogExpRoundTripRandom) {
  std::mt19937 gen(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Quaterniond q = Quaterniond(n(gen), n(gen), n(gen), n(gen)).normalized();
    EXPECT_LT(quat_distance(quat_exp(quat_log(q)), q), 1e-12) << i;
  }
}

TEST(Quaternion, LogOfIdentityIsZeroAndExpOfZeroIsIdentity) {
  EXPECT_EQ(quat_log(Quaterniond::Identity()), Vector3d::Zero());
  EXPECT_LT(quat_distance(quat_exp(Vector3d::Zero()), Quaterniond::Identity()), 1e-15);
  // theta tiny but non-zero keeps full precision (atan2, not acos).
  const Vector3d r(1e-10, -2e-10, 3e-10);
  EXPECT_LT((rotation_vector(from_rotation_vector(r)) - r).norm(), 1e-22);
}

TEST(Quaternion, LogNearHalfTurn) {
  for (double eps : {0.0, 1e-12, 1e-8, 1e-4}) {
    const double angle = std::numbers::pi - eps;
    const Vector3d axis = Vector3d(1, 2, -0.5).normalized();
    const Quaterniond q(Eigen::AngleAxisd(angle, axis));
    const Vector3d r = rotation_vector(q);
    EXPECT_NEAR(r.norm(), angle, 1e-12) << eps;
    EXPECT_LT((r.normalized() - axis).norm(), 1e-9) << eps;
    EXPECT_LT(quat_distance(from_rotation_vector(r), q), 1e-12) << eps;
  }
}

TEST(Quaternion, ShortWayPicksNonNegativeScalar) {
  const Quaterniond q(-0.5, 0.5, 0.5, 0.5);
  const Quaterniond s = short_way(q);
  EXPECT_GE(s.w(), 0.0);
  EXPECT_LT(quat_distance(s, Quaterniond(0.5, -0.5, -0.5, -0.5)), 1e-15);
  // The rotation vector of the short representative never exceeds pi.
  EXPECT_LE(rotation_vector(s).norm(), std::numbers::pi + 1e-12);
  EXPECT_GT(rotation_vector(q).norm(), std::numbers::pi);
}

TEST(Quaternion, TiltAndYaw) {
  EXPECT_NEAR(tilt_angle(Quaterniond(Eigen::AngleAxisd(0.3, Vector3d::UnitX()))), 0.3, 1e-12);
  EXPECT_NEAR(tilt_angle(yaw_rotation(2.0)), 0.0, 1e-12);
  EXPECT_NEAR(tilt_angle(Quaterniond(0, 1, 0, 0)), std::numbers::pi, 1e-12);
}
