// Sticks to set-point: speeds, heading frame, deceleration, workspace walls, height targets, yaw.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "joystick/setpoint_integrator.hpp"

using namespace pf;
using namespace pf::joystick;

namespace {

constexpr double kDt = 0.01;
constexpr double kPi = std::numbers::pi;

struct Trace {
  double max_step = 0.0;       // largest per-step position change [m]
  double max_dv_xy = 0.0;      // largest per-step change of horizontal velocity [m/s]
  double max_dv_z = 0.0;       // largest per-step change of vertical velocity [m/s]
  bool left_box = false;       // ever outside the shrunk box
  bool broke_braking = false;  // ever faster toward a wall than sqrt(2 a d)
};

Trace hold(SetpointIntegrator& integrator, const StickCommand& sticks, double seconds) {
  Trace run;
  const int steps = static_cast<int>(std::lround(seconds / kDt));
  const auto& lim = integrator.limits();
  for (int i = 0; i < steps; ++i) {
    const control::Reference before = integrator.current();
    const control::Reference after = integrator.step(sticks, kDt);
    run.max_step = std::max(run.max_step, (after.position - before.position).norm());
    run.max_dv_xy = std::max(run.max_dv_xy, (after.velocity - before.velocity).head<2>().norm());
    run.max_dv_z = std::max(run.max_dv_z, std::abs(after.velocity.z() - before.velocity.z()));
    for (int k = 0; k < 3; ++k) {
      const double lo = integrator.lower()[k], hi = integrator.upper()[k];
      if (after.position[k] < lo || after.position[k] > hi) run.left_box = true;
      const double accel = k < 2 ? lim.max_accel_xy : lim.max_accel_z;
      const double d = after.velocity[k] > 0 ? hi - after.position[k] : after.position[k] - lo;
      // The velocity is capped from the distance before the move, so allow the last step's travel.
      if (std::abs(after.velocity[k]) >
          std::sqrt(2.0 * accel * (d + std::abs(after.velocity[k]) * kDt)) + 1e-9) {
        run.broke_braking = true;
      }
    }
  }
  return run;
}

}  // namespace

TEST(SetpointIntegrator, StartsAtTheBoxCentreUntilReset) {
  SetpointIntegrator integrator({}, {});
  // The middle of the box the set-point may use: walls and ceiling shrunk, the floor is the ground.
  EXPECT_EQ(integrator.current().position, Eigen::Vector3d(0, 0, 0.9));
  EXPECT_EQ(integrator.current().velocity, Eigen::Vector3d::Zero());
  EXPECT_EQ(integrator.current().yaw, 0.0);
  EXPECT_EQ(integrator.lower(), Eigen::Vector3d(-1.3, -1.3, 0.0));
  EXPECT_EQ(integrator.upper(), Eigen::Vector3d(1.3, 1.3, 1.8));
}

TEST(SetpointIntegrator, RefusesImpossibleLimitsAndBoxes) {
  Workspace thin;
  thin.min.z() = 0.0;
  thin.max.z() = 0.4;  // exactly twice the margin: no room
  EXPECT_THROW(SetpointIntegrator({}, thin), std::invalid_argument);
  Workspace inverted;
  inverted.min.x() = 2.0;
  EXPECT_THROW(SetpointIntegrator({}, inverted), std::invalid_argument);
  Workspace negative_margin;
  negative_margin.margin = -0.1;
  EXPECT_THROW(SetpointIntegrator({}, negative_margin), std::invalid_argument);
  Workspace nan_box;
  nan_box.max.y() = std::nan("");
  EXPECT_THROW(SetpointIntegrator({}, nan_box), std::invalid_argument);

  StickLimits zero_speed;
  zero_speed.max_speed_xy = 0.0;
  EXPECT_THROW(SetpointIntegrator(zero_speed, {}), std::invalid_argument);
  StickLimits nan_accel;
  nan_accel.max_accel_z = std::nan("");
  EXPECT_THROW(SetpointIntegrator(nan_accel, {}), std::invalid_argument);
  StickLimits negative_descent;
  negative_descent.max_descent = -1.0;
  EXPECT_THROW(SetpointIntegrator(negative_descent, {}), std::invalid_argument);
}

TEST(SetpointIntegrator, ResetClampsIntoTheShrunkBox) {
  SetpointIntegrator integrator({}, {});
  integrator.set_height_target(1.5);
  integrator.reset({5, -5, -1}, 7.0);
  EXPECT_EQ(integrator.current().position, Eigen::Vector3d(1.3, -1.3, 0.0));
  EXPECT_NEAR(integrator.current().yaw, 7.0 - 2 * kPi, 1e-12);
  EXPECT_FALSE(integrator.height_target());
  integrator.reset({std::nan(""), 0.5, 1.0}, std::nan(""));
  EXPECT_EQ(integrator.current().position, Eigen::Vector3d(0, 0.5, 1.0));
  EXPECT_EQ(integrator.current().yaw, 0.0);
}

TEST(SetpointIntegrator, ConstantStickRampsToFullSpeed) {
  SetpointIntegrator integrator({}, {});
  integrator.reset({0, 0, 1}, 0.0);
  // max_accel_xy 2 m/s^2 to max_speed_xy 1 m/s: 0.5 s of ramp (0.25 m), then 0.5 s at 1 m/s.
  hold(integrator, {1, 0, 0, 0}, 0.25);
  EXPECT_NEAR(integrator.current().velocity.x(), 0.5, 1e-9);
  const Trace run = hold(integrator, {1, 0, 0, 0}, 0.75);
  const control::Reference& r = integrator.current();
  EXPECT_NEAR(r.velocity.x(), 1.0, 1e-9);
  EXPECT_NEAR(r.velocity.y(), 0.0, 1e-12);
  EXPECT_NEAR(r.velocity.z(), 0.0, 1e-12);
  EXPECT_NEAR(r.position.x(), 0.75, 0.01);  // Euler with dt 0.01 gives 0.755
  EXPECT_NEAR(r.position.y(), 0.0, 1e-12);
  EXPECT_NEAR(r.position.z(), 1.0, 1e-12);
  EXPECT_LE(run.max_dv_xy, 2.0 * kDt + 1e-12);

  // Climb at max_climb 0.5 m/s after a 0.25 s ramp.
  integrator.reset({0, 0, 0.5}, 0.0);
  hold(integrator, {0, 0, 1, 0}, 1.0);
  EXPECT_NEAR(integrator.current().velocity.z(), 0.5, 1e-9);
  EXPECT_NEAR(integrator.current().position.z(), 0.5 + 0.0625 + 0.375, 0.01);
  // Half stick down: half of max_descent.
  hold(integrator, {0, 0, -0.5, 0}, 1.0);
  EXPECT_NEAR(integrator.current().velocity.z(), -0.25, 1e-9);
}

TEST(SetpointIntegrator, HorizontalSticksActInTheHeadingFrame) {
  SetpointIntegrator integrator({}, {});
  integrator.reset({0, 0, 1}, kPi / 2);  // facing +y
  hold(integrator, {1, 0, 0, 0}, 1.0);
  EXPECT_NEAR(integrator.current().position.x(), 0.0, 1e-9);
  EXPECT_NEAR(integrator.current().position.y(), 0.75, 0.01);
  EXPECT_NEAR(integrator.current().velocity.y(), 1.0, 1e-9);

  integrator.reset({0, 0, 1}, kPi / 2);
  hold(integrator, {0, 1, 0, 0}, 1.0);  // left of +y is -x
  EXPECT_NEAR(integrator.current().position.x(), -0.75, 0.01);
  EXPECT_NEAR(integrator.current().position.y(), 0.0, 1e-9);

  integrator.reset({0, 0, 1}, 0.0);
  hold(integrator, {0, 1, 0, 0}, 1.0);  // left of +x is +y
  EXPECT_NEAR(integrator.current().position.y(), 0.75, 0.01);

  integrator.reset({0, 0, 1}, 0.0);
  hold(integrator, {1, 1, 0, 0}, 1.0);  // a diagonal is no faster than full speed
  EXPECT_NEAR(integrator.current().velocity.norm(), 1.0, 1e-9);
  EXPECT_NEAR(integrator.current().velocity.x(), integrator.current().velocity.y(), 1e-12);
}

TEST(SetpointIntegrator, ReleaseDeceleratesWithoutAJump) {
  SetpointIntegrator integrator({}, {});
  integrator.reset({-1.0, 0, 1}, 0.0);
  const Trace moving = hold(integrator, {1, 0, 0, 0}, 1.0);
  const control::Reference at_release = integrator.current();
  const Trace release = hold(integrator, {0, 0, 0, 0}, 1.0);
  const control::Reference& r = integrator.current();
  for (const Trace& run : {moving, release}) {
    EXPECT_LE(run.max_step, 1.0 * kDt + 1e-12);
    EXPECT_LE(run.max_dv_xy, 2.0 * kDt + 1e-12);
    EXPECT_LE(run.max_dv_z, 2.0 * kDt + 1e-12);
  }
  EXPECT_EQ(r.velocity, Eigen::Vector3d::Zero());
  // From 1 m/s at 2 m/s^2: stops within v^2 / (2 a) = 0.25 m (+ one step).
  EXPECT_GT(r.position.x(), at_release.position.x() + 0.2);
  EXPECT_LT(r.position.x(), at_release.position.x() + 0.25 + kDt);
  const Eigen::Vector3d stopped = r.position;
  hold(integrator, {0, 0, 0, 0}, 0.5);
  EXPECT_EQ(integrator.current().position, stopped);
}

TEST(SetpointIntegrator, BrakesAndStopsAtEveryWall) {
  struct Case {
    const char* name;
    StickCommand sticks;
    int axis;
    bool upper;
  };
  const Case cases[] = {{"+x", {1, 0, 0, 0}, 0, true}, {"-x", {-1, 0, 0, 0}, 0, false},
                        {"+y", {0, 1, 0, 0}, 1, true}, {"-y", {0, -1, 0, 0}, 1, false},
                        {"+z", {0, 0, 1, 0}, 2, true}, {"-z", {0, 0, -1, 0}, 2, false}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    SetpointIntegrator integrator({}, {});
    integrator.reset({0, 0, 1}, 0.0);
    const Trace run = hold(integrator, c.sticks, 4.0);
    const control::Reference& r = integrator.current();
    const double wall = c.upper ? integrator.upper()[c.axis] : integrator.lower()[c.axis];
    EXPECT_FALSE(run.left_box);
    EXPECT_FALSE(run.broke_braking);
    EXPECT_EQ(r.position[c.axis], wall);
    EXPECT_EQ(r.velocity[c.axis], 0.0);
    // Braking instead of a hard stop from 1 m/s: the velocity loses max_accel dt per step, and on
    // the step that lands on the wall the last max_accel dt is zeroed too.
    EXPECT_LE(c.axis < 2 ? run.max_dv_xy : run.max_dv_z, 2.0 * 2.0 * kDt + 1e-9);
    // Pushing on keeps it there; pulling back leaves the wall.
    hold(integrator, c.sticks, 0.5);
    EXPECT_EQ(integrator.current().position[c.axis], wall);
    StickCommand back{-c.sticks.forward, -c.sticks.left, -c.sticks.up, 0};
    hold(integrator, back, 0.2);
    EXPECT_NE(integrator.current().position[c.axis], wall);
  }
}

TEST(SetpointIntegrator, CornerHeldDiagonallyStaysInside) {
  SetpointIntegrator integrator({}, {});
  integrator.reset({0, 0, 1}, 0.7);
  const Trace run = hold(integrator, {1, 1, 1, 0.3}, 5.0);
  EXPECT_FALSE(run.left_box);
  EXPECT_FALSE(run.broke_braking);
  EXPECT_LE(run.max_step, 1.0 * kDt * std::sqrt(2.0) + 1e-12);
}

TEST(SetpointIntegrator, TakeoffTargetIsReachedAndCleared) {
  SetpointIntegrator integrator({}, {});
  integrator.reset({0.3, -0.2, -0.1}, 0.0);  // below the floor: clamped to the ground
  EXPECT_EQ(integrator.current().position.z(), 0.0);
  integrator.set_height_target(1.0);
  ASSERT_TRUE(integrator.height_target());
  double max_z = 0.0, max_vz = 0.0;
  int steps = 0;
  for (; steps < 400 && integrator.height_target(); ++steps) {
    const control::Reference r = integrator.step({}, kDt);
    max_z = std::max(max_z, r.position.z());
    max_vz = std::max(max_vz, r.velocity.z());
  }
  EXPECT_FALSE(integrator.height_target());
  // 1 m at 0.5 m/s with 0.25 s ramps at each end: about 2.25 s.
  EXPECT_NEAR(steps * kDt, 2.25, 0.1);
  EXPECT_EQ(integrator.current().position.z(), 1.0);
  EXPECT_EQ(integrator.current().velocity.z(), 0.0);
  EXPECT_LE(max_z, 1.0);
  EXPECT_LE(max_vz, 0.5 + 1e-12);
  EXPECT_NEAR(integrator.current().position.x(), 0.3, 1e-12);
  EXPECT_NEAR(integrator.current().position.y(), -0.2, 1e-12);

  // Landing below the box: clamped to its floor, the ground (no margin there).
  integrator.set_height_target(-3.0);
  EXPECT_EQ(*integrator.height_target(), 0.0);
  hold(integrator, {}, 3.0);
  EXPECT_FALSE(integrator.height_target());
  EXPECT_EQ(integrator.current().position.z(), 0.0);
}

TEST(SetpointIntegrator, UpStickOrNulloptCancelsTheHeightTarget) {
  SetpointIntegrator integrator({}, {});
  integrator.reset({0, 0, 0.5}, 0.0);
  integrator.set_height_target(1.5);
  hold(integrator, {}, 0.5);
  EXPECT_TRUE(integrator.height_target());
  integrator.step({0, 0, -0.2, 0}, kDt);
  EXPECT_FALSE(integrator.height_target());

  integrator.set_height_target(1.5);
  hold(integrator, {1, 0, 0, 0.5}, 0.2);  // other sticks leave it alone
  EXPECT_TRUE(integrator.height_target());
  integrator.set_height_target(std::nullopt);
  EXPECT_FALSE(integrator.height_target());
  const Trace run = hold(integrator, {}, 1.0);  // and it decelerates to a stop
  EXPECT_LE(run.max_dv_z, 2.0 * kDt + 1e-12);
  EXPECT_EQ(integrator.current().velocity.z(), 0.0);

  integrator.set_height_target(std::nan(""));
  EXPECT_FALSE(integrator.height_target());
}

TEST(SetpointIntegrator, YawIsIntegratedAndWrapped) {
  SetpointIntegrator integrator({}, {});
  integrator.reset({0, 0, 1}, 0.0);
  double min_yaw = 10.0, max_yaw = -10.0;
  for (int i = 0; i < 400; ++i) {
    const double yaw = integrator.step({0, 0, 0, 1}, kDt).yaw;
    min_yaw = std::min(min_yaw, yaw);
    max_yaw = std::max(max_yaw, yaw);
  }
  EXPECT_NEAR(integrator.current().yaw, 4.0 - 2 * kPi, 1e-9);  // 4 s at 1 rad/s
  EXPECT_GT(min_yaw, -kPi);
  EXPECT_LE(max_yaw, kPi);
  hold(integrator, {0, 0, 0, -0.5}, 2.0);  // back by 1 rad, across the wrap again
  EXPECT_NEAR(integrator.current().yaw, 3.0, 1e-9);

  EXPECT_EQ(wrap_angle(-kPi), kPi);
  EXPECT_EQ(wrap_angle(kPi), kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.5), -0.5, 1e-15);
}

TEST(SetpointIntegrator, BadDtOrSticksChangeNothingUnsafe) {
  SetpointIntegrator integrator({}, {});
  integrator.reset({0.1, 0.2, 1.1}, 0.3);
  hold(integrator, {0.5, 0, 0, 0}, 0.1);
  const control::Reference before = integrator.current();
  for (double dt : {0.0, -0.01, std::nan(""), std::numeric_limits<double>::infinity()}) {
    const control::Reference r = integrator.step({1, 1, 1, 1}, dt);
    EXPECT_EQ(r.position, before.position);
    EXPECT_EQ(r.velocity, before.velocity);
    EXPECT_EQ(r.yaw, before.yaw);
  }
  const control::Reference r =
      integrator.step({std::nan(""), 5.0, -std::numeric_limits<double>::infinity(), 0}, kDt);
  EXPECT_TRUE(r.position.allFinite());
  EXPECT_TRUE(r.velocity.allFinite());
  EXPECT_LE(r.velocity.norm(), 1.0 + 1e-12);
}
