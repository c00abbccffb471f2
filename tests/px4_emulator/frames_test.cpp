#include "px4_emulator/frames.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace pf::px4emu;

namespace {
void expect_same_attitude(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double tol = 1e-12) {
  EXPECT_NEAR(std::abs(a.dot(b)), 1.0, tol) << a.coeffs().transpose() << " vs " << b.coeffs().transpose();
}
}  // namespace

TEST(Px4Frames, WorldAndBodyVectors) {
  EXPECT_TRUE(enu_to_ned({1, 2, 3}).isApprox(Eigen::Vector3d(2, 1, -3)));
  EXPECT_TRUE(ned_to_enu({2, 1, -3}).isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(flu_to_frd({1, 2, 3}).isApprox(Eigen::Vector3d(1, -2, -3)));
  EXPECT_TRUE(frd_to_flu({1, -2, -3}).isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_DOUBLE_EQ(ned_from_enu().determinant(), 1.0);
  EXPECT_DOUBLE_EQ(frd_from_flu().determinant(), 1.0);
}

TEST(Px4Frames, NoseEastIsYaw90InNed) {
  const Eigen::Quaterniond q = enu_flu_to_ned_frd(Eigen::Quaterniond::Identity());
  expect_same_attitude(q, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())));
  EXPECT_NEAR(yaw_ned(q), M_PI / 2, 1e-12);
  // Nose north in ENU (yaw +90 about up) is NED's identity.
  const Eigen::Quaterniond north(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  expect_same_attitude(enu_flu_to_ned_frd(north), Eigen::Quaterniond::Identity());
  EXPECT_GE(enu_flu_to_ned_frd(north).w(), 0.0);
}

TEST(Px4Frames, AttitudeMapsBodyVectorsConsistently) {
  std::srand(7);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Quaterniond q_enu = Eigen::Quaterniond(Eigen::Vector4d::Random()).normalized();
    const Eigen::Vector3d v_flu = Eigen::Vector3d::Random();
    const Eigen::Quaterniond q_ned = enu_flu_to_ned_frd(q_enu);
    // The same physical vector, seen in either pair of frames.
    EXPECT_TRUE((q_ned * flu_to_frd(v_flu)).isApprox(enu_to_ned(q_enu * v_flu), 1e-12));
    expect_same_attitude(ned_frd_to_enu_flu(q_ned), q_enu);
    // Against the closed form in BRIDGES.md section 2, derived elsewhere: (w+z, x+y, x-y, w-z)/sqrt 2.
    const double k = std::sqrt(0.5);
    const Eigen::Quaterniond closed(k * (q_enu.w() + q_enu.z()), k * (q_enu.x() + q_enu.y()),
                                    k * (q_enu.x() - q_enu.y()), k * (q_enu.w() - q_enu.z()));
    expect_same_attitude(q_ned, closed);
  }
}

TEST(Px4Frames, StateRoundTrip) {
  pf::sim::RigidBodyState s;
  s.position = {1, 2, 3};
  s.velocity = {-1, 0.5, 2};
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  s.omega_body = {0.1, -0.2, 0.3};
  const NedState n = to_ned(s);
  EXPECT_TRUE(n.position_ned.isApprox(Eigen::Vector3d(2, 1, -3)));
  EXPECT_TRUE(n.velocity_ned.isApprox(Eigen::Vector3d(0.5, -1, -2)));
  EXPECT_TRUE(n.omega_frd.isApprox(Eigen::Vector3d(0.1, 0.2, -0.3)));
  const pf::sim::RigidBodyState back = to_enu(n);
  EXPECT_TRUE(back.position.isApprox(s.position));
  EXPECT_TRUE(back.omega_body.isApprox(s.omega_body));
  expect_same_attitude(back.orientation, s.orientation);
}
