#include "px4_emulator/allocation.hpp"

#include <gtest/gtest.h>

using namespace pf::px4emu;

namespace {
const Airframe kFrame{0.18, 2.5, 0.016};
}

TEST(Px4Allocation, UnsaturatedWrenchIsTheDocumentedScaling) {
  const QuadXAllocator alloc(kFrame);
  const Eigen::Vector3d thrust(0, 0, -0.45);
  const Eigen::Vector3d torque(0.05, -0.08, 0.1);
  const Allocation a = alloc.from_normalized(thrust, torque);
  EXPECT_FALSE(a.saturated);
  EXPECT_NEAR(a.applied.thrust_n, 0.45 * 4 * 2.5, 1e-12);
  EXPECT_NEAR(a.applied.torque_frd.x(), 0.05 * 2 * 0.18 * 2.5, 1e-12);
  EXPECT_NEAR(a.applied.torque_frd.y(), -0.08 * 2 * 0.18 * 2.5, 1e-12);
  EXPECT_NEAR(a.applied.torque_frd.z(), 0.1 * 4 * 0.016 * 2.5, 1e-12);
  for (double u : a.motors) {
    EXPECT_GT(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

TEST(Px4Allocation, MotorPatternPerAxis) {
  const QuadXAllocator alloc(kFrame);
  // Order: front-right, rear-left, front-left, rear-right. Hover everywhere at u = 0.5.
  const Eigen::Vector3d hover(0, 0, -0.5);
  auto u = alloc.from_normalized(hover, {0, 0, 0}).motors;
  for (double m : u) EXPECT_NEAR(m, 0.5, 1e-12);
  // Full-scale roll right (tau_x = 1): the left motors up by 1/sqrt 2, the right ones down.
  u = alloc.from_normalized(hover, {0.5, 0, 0}).motors;
  EXPECT_NEAR(u[2] - 0.5, 0.5 / std::sqrt(2.0), 1e-12);  // front-left
  EXPECT_NEAR(u[1] - 0.5, 0.5 / std::sqrt(2.0), 1e-12);  // rear-left
  EXPECT_NEAR(u[0] - 0.5, -0.5 / std::sqrt(2.0), 1e-12);
  // Pitch up (tau_y > 0): the front motors push harder.
  u = alloc.from_normalized(hover, {0, 0.2, 0}).motors;
  EXPECT_GT(u[0], 0.5);
  EXPECT_GT(u[2], 0.5);
  EXPECT_LT(u[1], 0.5);
  // Yaw right (tau_z > 0): the counter-clockwise rotors (1, 2) speed up; yaw 1 moves each by 1.
  u = alloc.from_normalized(hover, {0, 0, 0.25}).motors;
  EXPECT_NEAR(u[0], 0.75, 1e-12);
  EXPECT_NEAR(u[1], 0.75, 1e-12);
  EXPECT_NEAR(u[2], 0.25, 1e-12);
  // All motors at 1 is thrust_z = -1.
  u = alloc.from_normalized({0, 0, -1}, {0, 0, 0}).motors;
  for (double m : u) EXPECT_NEAR(m, 1.0, 1e-12);
}

TEST(Px4Allocation, MotorsSaturateAndTheAppliedWrenchShowsIt) {
  const QuadXAllocator alloc(kFrame);
  const Allocation a = alloc.from_normalized({0, 0, -0.9}, {0.5, 0, 0});
  EXPECT_TRUE(a.saturated);
  EXPECT_GT(a.unclipped[2], 1.0);
  EXPECT_DOUBLE_EQ(a.motors[2], 1.0);
  // Less roll than asked for; thrust also off the request.
  EXPECT_LT(a.applied.torque_frd.x(), 0.5 * 2 * 0.18 * 2.5 - 1e-6);
  const Allocation off = alloc.from_normalized({0, 0, 0.3}, {0, 0, 0});  // "down" thrust: motors at 0
  for (double m : off.motors) EXPECT_DOUBLE_EQ(m, 0.0);
  EXPECT_TRUE(off.saturated);
  EXPECT_DOUBLE_EQ(off.applied.thrust_n, 0.0);
}

TEST(Px4Allocation, NanAxisCountsAsZero) {
  const QuadXAllocator alloc(kFrame);
  const Allocation a = alloc.from_normalized({0, 0, std::nan("")}, {std::nan(""), 0, 0});
  EXPECT_DOUBLE_EQ(a.applied.thrust_n, 0.0);
  EXPECT_DOUBLE_EQ(a.applied.torque_frd.x(), 0.0);
}
