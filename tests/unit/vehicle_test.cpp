#include "vehicle/vehicle.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

using namespace pf::vehicle;
using Eigen::Vector3d;

namespace {

// Records what the base lets through, and nothing else.
class MockBackend final : public Vehicle {
 public:
  using Vehicle::Vehicle;
  std::vector<ActuatorSetpoint> applied;
  int cuts = 0;
  std::vector<Arming> arming_changes;

 protected:
  void apply(const ActuatorSetpoint& s) override { applied.push_back(s); }
  void cut_motors() override { ++cuts; }
  void on_arming_changed(Arming a, const std::string&) override { arming_changes.push_back(a); }
};

constexpr uint64_t kMs = 1'000'000;

Command ready_command(uint64_t stamp_ns, double thrust = 4.0) {
  Command c;
  c.state_stamp_ns = stamp_ns;
  c.thrust = thrust;
  c.torque_body = Vector3d(0.01, -0.02, 0.0);
  c.controller_ready = true;
  return c;
}

SafetyConfig config() {
  SafetyConfig s;
  s.command_timeout_s = 0.02;
  s.disarm_after_stale_s = 0.5;
  return s;
}

// A backend armed at t = 10 ms with one command seen.
void arm(MockBackend& v, uint64_t now) {
  v.submit(ready_command(now), now);
  ASSERT_TRUE(v.control(ControlAction::Arm, "test", now).accepted);
}

}  // namespace

TEST(VehicleBase, IgnoresCommandsUntilArmed) {
  MockBackend v(config());
  EXPECT_EQ(v.submit(ready_command(0), 0), Verdict::NotArmed);
  EXPECT_TRUE(v.applied.empty());
  EXPECT_EQ(v.status(0).commands_refused, 1u);
  EXPECT_EQ(v.arming(), Arming::Disarmed);
}

TEST(VehicleBase, ArmRefusedWithoutAnyCommand) {
  MockBackend v(config());
  const auto r = v.control(ControlAction::Arm, "ops", 0);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("no command from the controller"), std::string::npos) << r.reason;
  EXPECT_NE(v.status(0).reason.find("refused"), std::string::npos);
}

TEST(VehicleBase, ArmRefusedWithStaleCommandsSaysHowOld) {
  MockBackend v(config());
  v.submit(ready_command(0), 0);
  const auto r = v.control(ControlAction::Arm, "ops", 530 * kMs);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("stale"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("0.530 s"), std::string::npos) << r.reason;
  EXPECT_FALSE(v.status(530 * kMs).armable);
  EXPECT_NE(v.status(530 * kMs).not_armable.find("stale"), std::string::npos)
      << "the status says why, before any ARM";
}

TEST(VehicleBase, ArmRefusedWhileTheControllerIsNotReady) {
  MockBackend v(config());
  Command c = ready_command(0);
  c.controller_ready = false;
  v.submit(c, 0);
  const auto r = v.control(ControlAction::Arm, "ops", 0);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("controller not ready"), std::string::npos) << r.reason;
}

TEST(VehicleBase, ArmAcceptedWithFreshReadyCommandsThenApplies) {
  MockBackend v(config());
  EXPECT_TRUE(v.status(0).armable == false);
  v.submit(ready_command(0), 0);
  EXPECT_TRUE(v.status(0).armable);
  EXPECT_TRUE(v.control(ControlAction::Arm, "ops", 0).accepted);
  EXPECT_EQ(v.arming(), Arming::Armed);
  EXPECT_EQ(v.status(0).not_armable, "");
  EXPECT_EQ(v.submit(ready_command(2 * kMs, 4.2), 2 * kMs), Verdict::Applied);
  ASSERT_EQ(v.applied.size(), 1u);
  EXPECT_EQ(v.applied[0].thrust, 4.2);
  EXPECT_EQ(v.applied[0].torque_body, Vector3d(0.01, -0.02, 0.0));
  const auto st = v.status(2 * kMs);
  EXPECT_TRUE(st.motors_on);
  EXPECT_EQ(st.last_control_sender, "ops");
  EXPECT_EQ(v.arming_changes, std::vector<Arming>{Arming::Armed});
}

TEST(VehicleBase, RefusesNonFiniteCommandsEvenWhenArmed) {
  MockBackend v(config());
  arm(v, 0);
  const uint64_t refused_before = v.status(0).commands_refused;  // the one seen before the ARM
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(v.submit(ready_command(1 * kMs, nan), 1 * kMs), Verdict::NotFinite);
  Command c = ready_command(1 * kMs);
  c.torque_body.y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(v.submit(c, 1 * kMs), Verdict::NotFinite);
  EXPECT_TRUE(v.applied.empty());
  EXPECT_EQ(v.status(1 * kMs).commands_refused, refused_before + 2);
}

TEST(VehicleBase, RefusesACommandAnsweringAnOldState) {
  MockBackend v(config());
  arm(v, 100 * kMs);
  EXPECT_EQ(v.submit(ready_command(50 * kMs), 100 * kMs), Verdict::Stale);
  EXPECT_TRUE(v.applied.empty());
  EXPECT_EQ(v.submit(ready_command(85 * kMs), 100 * kMs), Verdict::Applied);  // 15 ms: within 20 ms
}

TEST(VehicleBase, ClampsToItsLimitsAndCounts) {
  SafetyConfig s = config();
  s.limits_enabled = true;
  s.max_thrust_n = 8.0;
  s.max_torque_nm = 0.5;
  MockBackend v(s);
  arm(v, 0);
  Command c = ready_command(0, 12.0);
  c.torque_body = Vector3d(2.0, -3.0, 0.1);
  EXPECT_EQ(v.submit(c, 0), Verdict::Clamped);
  EXPECT_EQ(v.submit(ready_command(0, -1.0), 0), Verdict::Clamped);
  ASSERT_EQ(v.applied.size(), 2u);
  EXPECT_EQ(v.applied[0].thrust, 8.0);
  EXPECT_EQ(v.applied[0].torque_body, Vector3d(0.5, -0.5, 0.1));
  EXPECT_EQ(v.applied[1].thrust, 0.0);
  EXPECT_EQ(v.status(0).commands_clamped, 2u);
}

TEST(VehicleBase, StaleCommandsCutTheMotorsThenDisarm) {
  MockBackend v(config());
  arm(v, 0);
  ASSERT_EQ(v.submit(ready_command(0), 0), Verdict::Applied);
  v.tick(20 * kMs);  // exactly the timeout: still fresh
  EXPECT_EQ(v.cuts, 0);
  v.tick(22 * kMs);
  EXPECT_EQ(v.cuts, 1);
  auto st = v.status(22 * kMs);
  EXPECT_FALSE(st.motors_on);
  EXPECT_EQ(st.stale_cuts, 1u);
  EXPECT_EQ(st.arming, Arming::Armed);
  EXPECT_NE(st.reason.find("stale"), std::string::npos) << st.reason;
  // A fresh command within the disarm delay resumes flight.
  EXPECT_EQ(v.submit(ready_command(30 * kMs), 30 * kMs), Verdict::Applied);
  EXPECT_TRUE(v.status(30 * kMs).motors_on);
  v.tick(531 * kMs);
  EXPECT_EQ(v.arming(), Arming::Disarmed);
  EXPECT_EQ(v.submit(ready_command(531 * kMs), 531 * kMs), Verdict::NotArmed);
}

// Late is what a monitor sees within a few command periods; the cut still waits for the timeout.
TEST(VehicleBase, CommandsLateIsFlaggedBeforeTheCutAndClearedByTheNextCommand) {
  SafetyConfig c = config();
  c.command_late_s = 0.006;
  MockBackend v(c);
  arm(v, 0);
  ASSERT_EQ(v.submit(ready_command(0), 0), Verdict::Applied);
  v.tick(6 * kMs);  // exactly the late limit: not late yet
  EXPECT_FALSE(v.status(6 * kMs).commands_late);
  const uint64_t version = v.status(6 * kMs).version;
  v.tick(7 * kMs);
  auto st = v.status(7 * kMs);
  EXPECT_TRUE(st.commands_late);
  EXPECT_TRUE(st.motors_on);  // detected, not acted on: the timeout is 20 ms
  EXPECT_EQ(v.cuts, 0);
  EXPECT_GT(st.version, version) << "a monitor publishing on change must see it at once";
  // The next command clears it.
  ASSERT_EQ(v.submit(ready_command(8 * kMs), 8 * kMs), Verdict::Applied);
  EXPECT_FALSE(v.status(8 * kMs).commands_late);
  // Late again, then cut: the cut ends the lateness (motors off is its own state).
  v.tick(15 * kMs);
  EXPECT_TRUE(v.status(15 * kMs).commands_late);
  v.tick(29 * kMs);
  st = v.status(29 * kMs);
  EXPECT_EQ(v.cuts, 1);
  EXPECT_FALSE(st.motors_on);
  EXPECT_FALSE(st.commands_late);
}

TEST(VehicleBase, CommandsLateOffByDefault) {
  MockBackend v(config());
  arm(v, 0);
  ASSERT_EQ(v.submit(ready_command(0), 0), Verdict::Applied);
  v.tick(19 * kMs);
  EXPECT_FALSE(v.status(19 * kMs).commands_late);
}

TEST(VehicleBase, ArmedWithoutCommandsTimesOutFromTheArming) {
  MockBackend v(config());
  v.submit(ready_command(0), 0);
  ASSERT_TRUE(v.control(ControlAction::Arm, "ops", 0).accepted);
  v.tick(1 * kMs);
  v.tick(600 * kMs);
  EXPECT_EQ(v.arming(), Arming::Disarmed);
}

TEST(VehicleBase, DeadlineMissRunsTheStalenessCheckAtOnce) {
  MockBackend v(config());
  arm(v, 0);
  v.submit(ready_command(0), 0);
  v.deadline_missed(25 * kMs);
  EXPECT_EQ(v.cuts, 1);
  EXPECT_EQ(v.status(25 * kMs).deadline_misses, 1u);
}

TEST(VehicleBase, KillCutsAtOnceAndLatchesUntilDisarmThenArm) {
  MockBackend v(config());
  arm(v, 0);
  v.submit(ready_command(0), 0);
  EXPECT_TRUE(v.control(ControlAction::Kill, "big red button", 1 * kMs).accepted);
  EXPECT_EQ(v.cuts, 1);
  EXPECT_EQ(v.arming(), Arming::Killed);
  EXPECT_EQ(v.submit(ready_command(2 * kMs), 2 * kMs), Verdict::Killed);
  EXPECT_EQ(v.applied.size(), 1u);
  const auto refused = v.control(ControlAction::Arm, "ops", 2 * kMs);
  EXPECT_FALSE(refused.accepted);
  EXPECT_NE(refused.reason.find("DISARM"), std::string::npos) << refused.reason;
  EXPECT_EQ(v.status(2 * kMs).last_control_sender, "ops");
  EXPECT_TRUE(v.control(ControlAction::Disarm, "ops", 3 * kMs).accepted);
  v.submit(ready_command(3 * kMs), 3 * kMs);
  EXPECT_TRUE(v.control(ControlAction::Arm, "ops", 3 * kMs).accepted);
  EXPECT_EQ(v.submit(ready_command(4 * kMs), 4 * kMs), Verdict::Applied);
  EXPECT_EQ(v.arming_changes,
            (std::vector<Arming>{Arming::Armed, Arming::Killed, Arming::Disarmed, Arming::Armed}));
}

TEST(VehicleBase, DisarmStopsTheMotors) {
  MockBackend v(config());
  arm(v, 0);
  v.submit(ready_command(0), 0);
  EXPECT_TRUE(v.control(ControlAction::Disarm, "ops", 1 * kMs).accepted);
  EXPECT_EQ(v.cuts, 1);
  EXPECT_FALSE(v.status(1 * kMs).motors_on);
  EXPECT_EQ(v.submit(ready_command(2 * kMs), 2 * kMs), Verdict::NotArmed);
}

TEST(VehicleBase, StatusVersionChangesOncePerKindOfRefusal) {
  MockBackend v(config());
  arm(v, 100 * kMs);
  const uint64_t before = v.status(100 * kMs).version;
  for (int i = 0; i < 50; ++i)
    v.submit(ready_command(static_cast<uint64_t>(i) * kMs), 100 * kMs);  // all stale, ages differ
  EXPECT_EQ(v.status(100 * kMs).version, before + 1);
}
