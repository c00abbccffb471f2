#include "controller/setpoint_mux.hpp"

#include <gtest/gtest.h>

#include <cmath>

using pf::control::Reference;
using pf::controller::HandoverLimits;
using pf::controller::SetpointMux;

namespace {
constexpr uint64_t kMs = 1'000'000;
Reference at(double x, double y, double z, double yaw = 0.0) {
  Reference r;
  r.position = {x, y, z};
  r.yaw = yaw;
  return r;
}
}  // namespace

TEST(SetpointMux, NothingBeforeTheFirstClaim) {
  SetpointMux mux({}, 2500 * kMs);
  EXPECT_FALSE(mux.update(0));
  EXPECT_FALSE(mux.has_owner());
}

TEST(SetpointMux, OneSourceIsPassedThroughBitForBit) {
  SetpointMux mux({}, 2500 * kMs);
  Reference r = at(0.1, -0.2, 1.0, 0.3);
  r.velocity = {0.01, 0.02, 0.03};
  mux.offer("mission", 100, false, r, 0);
  auto out = mux.update(0);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->position, r.position);
  EXPECT_EQ(out->velocity, r.velocity);
  EXPECT_EQ(out->yaw, r.yaw);
  const uint64_t v = mux.version();
  // A far-away step of the owner itself is the mission's own business: no slew.
  mux.offer("mission", 100, false, at(5, 5, 2), 10 * kMs);
  out = mux.update(10 * kMs);
  EXPECT_EQ(out->position, Eigen::Vector3d(5, 5, 2));
  EXPECT_GT(mux.version(), v);
  EXPECT_FALSE(mux.in_handover());
  EXPECT_EQ(mux.handovers(), 0u);
}

TEST(SetpointMux, ARepublishedSampleOfTheOwnerIsNews) {
  SetpointMux mux({}, 2500 * kMs);
  mux.offer("mission", 100, false, at(0, 0, 1), 0);
  mux.update(0);
  const uint64_t v = mux.version();
  mux.offer("mission", 100, false, at(0, 0, 1), 1000 * kMs);
  mux.update(1000 * kMs);
  EXPECT_GT(mux.version(), v);
  EXPECT_EQ(mux.owner_received_ns(), 1000 * kMs);
  const uint64_t after = mux.version();
  mux.update(1010 * kMs);  // no sample, no slew: nothing new
  EXPECT_EQ(mux.version(), after);
}

TEST(SetpointMux, AHigherClaimTakesOverWithABoundedSlewThenPassesThrough) {
  HandoverLimits limits{0.5, 1.0};
  SetpointMux mux(limits, 2500 * kMs);
  mux.offer("mission", 100, false, at(0, 0, 1), 0);
  mux.update(0);
  Eigen::Vector3d previous = mux.update(0)->position;
  mux.offer("joystick", 200, false, at(1, 0, 1), 10 * kMs);
  uint64_t t = 10 * kMs;
  int steps = 0;
  for (; steps < 1000; ++steps, t += 10 * kMs) {
    const auto out = mux.update(t);
    ASSERT_TRUE(out);
    EXPECT_EQ(mux.owner(), "joystick");
    EXPECT_LE((out->position - previous).norm(), 0.5 * 0.010 + 1e-12) << "step " << steps;
    previous = out->position;
    if (!mux.in_handover()) break;
  }
  // 1 m at 0.5 m/s in 10 ms steps (the first update only starts the clock of the slew).
  EXPECT_NEAR(steps, 200, 2);
  EXPECT_EQ(previous, Eigen::Vector3d(1, 0, 1));
  EXPECT_EQ(mux.handovers(), 1u);
  mux.offer("joystick", 200, false, at(1.01, 0, 1), t);
  EXPECT_EQ(mux.update(t)->position, Eigen::Vector3d(1.01, 0, 1));
}

TEST(SetpointMux, TheSlewCatchesAMovingOwner) {
  SetpointMux mux({0.5, 1.0}, 2500 * kMs);
  mux.offer("mission", 100, false, at(0, 0, 1), 0);
  mux.update(0);
  uint64_t t = 0;
  double x = 0.2;
  for (int i = 0; i < 300 && (i == 0 || mux.in_handover()); ++i) {
    t += 10 * kMs;
    x += 1.0 * 0.010;  // the joystick flies away at 1 m/s
    Reference r = at(x, 0, 1);
    r.velocity = {1.0, 0, 0};
    mux.offer("joystick", 200, false, r, t);
    mux.update(t);
  }
  EXPECT_FALSE(mux.in_handover());
  EXPECT_NEAR(mux.update(t)->position.x(), x, 1e-12);
}

TEST(SetpointMux, ReleaseGivesCommandBackWithASlewToo) {
  SetpointMux mux({1.0, 1.0}, 2500 * kMs);
  mux.offer("mission", 100, false, at(0, 0, 1), 0);
  mux.offer("joystick", 200, false, at(0, 0, 1), 0);
  mux.update(0);
  EXPECT_EQ(mux.owner(), "joystick");
  mux.offer("joystick", 200, false, at(0.5, 0, 1), 100 * kMs);
  mux.update(100 * kMs);
  mux.offer("joystick", 200, true, at(0.5, 0, 1), 200 * kMs);
  const auto first = mux.update(200 * kMs);
  EXPECT_EQ(mux.owner(), "mission");
  EXPECT_TRUE(mux.in_handover());
  EXPECT_NEAR(first->position.x(), 0.5 - 0.1, 1e-12);  // 100 ms at 1 m/s toward the mission's
  EXPECT_GT(first->velocity.norm(), 0.0);
}

TEST(SetpointMux, AStaleOwnerLosesToAFreshClaimAndNoClaimHoldsTheLast) {
  SetpointMux mux({1.0, 1.0}, 2500 * kMs);
  mux.offer("joystick", 200, false, at(1, 1, 1), 0);
  mux.update(0);
  EXPECT_EQ(mux.owner(), "joystick");
  // Nobody else: the stale joystick's last set-point holds.
  EXPECT_EQ(mux.update(5000 * kMs)->position, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(mux.owner(), "joystick");
  mux.offer("mission", 100, false, at(1, 1, 2), 5000 * kMs);
  mux.update(5000 * kMs);
  EXPECT_EQ(mux.owner(), "mission");
  EXPECT_TRUE(mux.in_handover());
}

TEST(SetpointMux, ATieKeepsTheOwnerItHas) {
  SetpointMux mux({}, 2500 * kMs);
  mux.offer("b", 100, false, at(0, 0, 1), 0);
  mux.update(0);
  mux.offer("a", 100, false, at(0, 0, 2), 10 * kMs);
  mux.update(10 * kMs);
  EXPECT_EQ(mux.owner(), "b");
}

TEST(SetpointMux, YawTakesTheShortWayRound) {
  SetpointMux mux({10.0, 1.0}, 2500 * kMs);
  mux.offer("mission", 100, false, at(0, 0, 1, 3.0), 0);
  mux.update(0);
  mux.offer("joystick", 200, false, at(0, 0, 1, -3.0), 0);
  const auto out = mux.update(100 * kMs);
  // 3.0 -> -3.0 is 0.28 rad through +pi, not 6 rad back: 0.1 rad after 100 ms at 1 rad/s.
  EXPECT_NEAR(out->yaw, 3.1, 1e-12);
}
