#include <gtest/gtest.h>

#include <limits>

#include "controller/controller_core.hpp"

using namespace pf;
using Eigen::Vector3d;

namespace {
controller::ControllerCore make_core() { return controller::ControllerCore(control::load_profile("lab")); }
control::Reference at(double x, double y, double z) {
  control::Reference r;
  r.position = Vector3d(x, y, z);
  return r;
}
}  // namespace

TEST(ControllerCore, IdleUntilItHasASetpointAndAPose) {
  auto core = make_core();
  EXPECT_EQ(core.mode(), controller::Mode::Idle);
  EXPECT_EQ(core.on_attitude(Eigen::Quaterniond::Identity(), Vector3d::Zero()).thrust, 0.0);
  EXPECT_FALSE(core.on_pose(Vector3d::Zero(), Vector3d::Zero(), true, 0));  // no set-point yet
  ASSERT_TRUE(core.accept_setpoint(at(0, 0, 1)));
  EXPECT_TRUE(core.on_pose(Vector3d::Zero(), Vector3d::Zero(), true, 0));
  EXPECT_EQ(core.mode(), controller::Mode::Flying);
  EXPECT_GT(core.on_attitude(Eigen::Quaterniond::Identity(), Vector3d::Zero()).thrust, 0.0);
}

TEST(ControllerCore, NonFiniteOrAbsurdSetpointsAreDroppedAndCounted) {
  auto core = make_core();
  ASSERT_TRUE(core.accept_setpoint(at(0.5, 0, 1)));
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(core.accept_setpoint(at(nan, 0, 1)));
  EXPECT_FALSE(core.accept_setpoint(at(0, inf, 1)));
  EXPECT_FALSE(core.accept_setpoint(at(0, 0, 5000)));
  control::Reference bad_yaw = at(0, 0, 1);
  bad_yaw.yaw = nan;
  EXPECT_FALSE(core.accept_setpoint(bad_yaw));
  EXPECT_EQ(core.setpoints_rejected(), 4u);
  EXPECT_EQ(core.reference().position, Vector3d(0.5, 0, 1));  // the last valid one stays
  core.on_pose(Vector3d::Zero(), Vector3d::Zero(), true, 0);
  EXPECT_EQ(core.position_output().position_error.x(), -0.5);
}

TEST(ControllerCore, InvalidPosesDoNotRunThePositionLoop) {
  auto core = make_core();
  core.accept_setpoint(at(0, 0, 1));
  EXPECT_FALSE(core.on_pose(Vector3d(std::nan(""), 0, 0), Vector3d::Zero(), true, 0));
  EXPECT_FALSE(core.on_pose(Vector3d::Zero(), Vector3d::Zero(), false, 0));  // tracking lost
  EXPECT_EQ(core.poses_rejected(), 2u);
  EXPECT_EQ(core.mode(), controller::Mode::Idle);
}
