// PX4's offboard rules as pf-px4-bridge plays them (common/px4/offboard_supervisor.hpp), step by
// step on a fake clock.
#include "px4/offboard_supervisor.hpp"

#include <gtest/gtest.h>

#include "px4/px4_constants.hpp"
#include "px4/px4_vehicle.hpp"

namespace pf::px4 {
namespace {

constexpr uint64_t kMs = 1'000'000ull;

Px4Status status(uint8_t arming, uint8_t nav, bool preflight = true) {
  return {arming, nav, false, preflight};
}
const Px4Status kDisarmedManual = status(kArmingStateDisarmed, 0);
const Px4Status kArmedOffboard = status(kArmingStateArmed, kNavStateOffboard);

struct Rig {
  explicit Rig(const SupervisorConfig& c = {}) : config(c), sup(config) {}
  SupervisorConfig config;
  OffboardSupervisor sup;
  uint64_t now = 1000 * kMs;
  OffboardSupervisor::Actions step(uint64_t advance_ms = 10) {
    now += advance_ms * kMs;
    return sup.step(now);
  }
  // Runs the loop until a command goes out (or `limit_ms` passes).
  std::optional<Px4Command> next_command(uint64_t limit_ms = 3000) {
    for (uint64_t t = 0; t < limit_ms; t += 10) {
      auto a = step();
      if (!a.commands.empty()) return a.commands.front();
      sup.on_px4_status(last_px4, now);  // PX4 keeps reporting
    }
    return std::nullopt;
  }
  Px4Status last_px4 = kDisarmedManual;
  void px4(const Px4Status& s) {
    last_px4 = s;
    sup.on_px4_status(s, now);
  }
  bool has_event(const std::string& part, bool disarm_base) {
    for (const auto& e : sup.take_events())
      if (e.text.find(part) != std::string::npos && e.disarm_base == disarm_base) return true;
    return false;
  }
  void enter_offboard() {
    px4(kDisarmedManual);
    sup.request_arm(now);
    auto mode = next_command();
    ASSERT_TRUE(mode);
    sup.on_ack(kCmdDoSetMode, kResultAccepted, now);
    auto arm = next_command();
    ASSERT_TRUE(arm);
    sup.on_ack(kCmdComponentArmDisarm, kResultAccepted, now);
    step();
    px4(kArmedOffboard);
    ASSERT_EQ(sup.phase(), Phase::Offboard);
  }
};

TEST(OffboardSupervisor, HeartbeatStreamsFromTheStartAboveTwoHertz) {
  Rig r;
  int beats = 0;
  for (int i = 0; i < 100; ++i) beats += r.step(10).send_heartbeat;  // 1 s
  EXPECT_GE(beats, 19);
  EXPECT_LE(beats, 21);
}

TEST(OffboardSupervisor, NothingIsAskedOfPx4WithoutAnArm) {
  Rig r;
  r.px4(kDisarmedManual);
  EXPECT_FALSE(r.next_command(3000));
  EXPECT_FALSE(r.sup.setpoints_allowed(r.now));
}

TEST(OffboardSupervisor, ArmAsksForOffboardAfterTheWarmupThenArmsThenWaitsForPx4) {
  Rig r;
  r.px4(kDisarmedManual);
  const uint64_t armed_at = r.now;
  r.sup.request_arm(r.now);
  auto mode = r.next_command();
  ASSERT_TRUE(mode);
  EXPECT_EQ(mode->command, kCmdDoSetMode);
  EXPECT_EQ(mode->param1, 1.0f);
  EXPECT_EQ(mode->param2, 6.0f);
  EXPECT_GE(r.now - armed_at, static_cast<uint64_t>(r.config.warmup_s * 1e9) - 20 * kMs);
  EXPECT_FALSE(r.sup.setpoints_allowed(r.now));
  r.sup.on_ack(kCmdDoSetMode, kResultAccepted, r.now);
  auto arm = r.next_command();
  ASSERT_TRUE(arm);
  EXPECT_EQ(arm->command, kCmdComponentArmDisarm);
  EXPECT_EQ(arm->param1, 1.0f);
  r.sup.on_ack(kCmdComponentArmDisarm, kResultAccepted, r.now);
  r.step();
  EXPECT_EQ(r.sup.phase(), Phase::Confirming);
  EXPECT_FALSE(r.sup.setpoints_allowed(r.now)) << "acks alone are not PX4 reporting armed in OFFBOARD";
  r.px4(status(kArmingStateArmed, 2));  // armed, but in POSCTL
  EXPECT_FALSE(r.sup.setpoints_allowed(r.now));
  r.px4(kArmedOffboard);
  EXPECT_TRUE(r.sup.setpoints_allowed(r.now));
}

TEST(OffboardSupervisor, RefusedModeEndsTheAttemptWithPx4sReason) {
  Rig r;
  r.px4(kDisarmedManual);
  r.sup.request_arm(r.now);
  ASSERT_TRUE(r.next_command());
  r.sup.on_ack(kCmdDoSetMode, kResultDenied, r.now);
  EXPECT_EQ(r.sup.phase(), Phase::Idle);
  EXPECT_TRUE(r.has_event("PX4 refused OFFBOARD", true));
  EXPECT_FALSE(r.next_command(2000)) << "no ARM after a refused mode";
}

TEST(OffboardSupervisor, UnansweredCommandIsRetriedThenGivenUp) {
  Rig r;
  r.px4(kDisarmedManual);
  r.sup.request_arm(r.now);
  int sent = 0;
  std::vector<uint8_t> confirmations;
  for (int i = 0; i < 400; ++i) {
    for (const auto& c : r.step().commands) {
      ++sent;
      confirmations.push_back(c.confirmation);
    }
    r.px4(kDisarmedManual);
  }
  EXPECT_EQ(sent, r.config.command_attempts);
  EXPECT_EQ(confirmations, (std::vector<uint8_t>{0, 1, 2}));
  EXPECT_EQ(r.sup.phase(), Phase::Idle);
  EXPECT_TRUE(r.has_event("no ack from PX4", true));
}

TEST(OffboardSupervisor, LeavingOffboardStopsSetpointsAndIsNotUndone) {
  Rig r;
  r.enter_offboard();
  r.sup.take_events();
  r.px4({kArmingStateArmed, kNavStateAutoLand, true, true});
  EXPECT_FALSE(r.sup.setpoints_allowed(r.now));
  EXPECT_TRUE(r.has_event("PX4 left OFFBOARD", true));
  EXPECT_FALSE(r.next_command(3000)) << "OFFBOARD is not asked for again by itself";
}

TEST(OffboardSupervisor, LostCommandsAskForTheFailsafe) {
  Rig r;
  r.enter_offboard();
  r.sup.commands_lost(r.now);
  EXPECT_FALSE(r.sup.setpoints_allowed(r.now));
  auto c = r.next_command();
  ASSERT_TRUE(c);
  EXPECT_EQ(c->command, kCmdNavLand);
  r.sup.on_ack(kCmdNavLand, kResultAccepted, r.now);
  EXPECT_TRUE(r.sup.heartbeat_enabled());
  r.px4({kArmingStateArmed, kNavStateAutoLand, false, true});
  EXPECT_EQ(r.sup.phase(), Phase::Idle);
}

TEST(OffboardSupervisor, RefusedFailsafeStopsTheHeartbeatSoPx4sOwnFailsafeRuns) {
  Rig r;
  r.enter_offboard();
  r.sup.commands_lost(r.now);
  ASSERT_TRUE(r.next_command());
  r.sup.on_ack(kCmdNavLand, kResultDenied, r.now);
  EXPECT_FALSE(r.sup.heartbeat_enabled());
  int beats = 0;
  for (int i = 0; i < 100; ++i) beats += r.step().send_heartbeat;
  EXPECT_EQ(beats, 0);
}

TEST(OffboardSupervisor, FailsafeActionsMapToPx4Commands) {
  for (auto [action, command] : {std::pair{FailsafeAction::Hold, kCmdSetNavState},
                                 std::pair{FailsafeAction::Terminate, kCmdDoFlightTermination}}) {
    SupervisorConfig config;
    config.failsafe = action;
    Rig r(config);
    r.enter_offboard();
    r.sup.commands_lost(r.now);
    auto c = r.next_command();
    ASSERT_TRUE(c);
    EXPECT_EQ(c->command, command);
  }
  EXPECT_THROW(parse_failsafe_action("panic"), std::invalid_argument);
}

TEST(OffboardSupervisor, KillIsAForcedDisarm) {
  Rig r;
  r.enter_offboard();
  r.sup.request_disarm(true, r.now);
  EXPECT_FALSE(r.sup.setpoints_allowed(r.now));
  auto c = r.next_command();
  ASSERT_TRUE(c);
  EXPECT_EQ(c->command, kCmdComponentArmDisarm);
  EXPECT_EQ(c->param1, 0.0f);
  EXPECT_EQ(c->param2, kForceDisarmMagic);
}

TEST(OffboardSupervisor, SilentPx4StopsSetpointsAndBlocksArming) {
  Rig r;
  r.enter_offboard();
  std::string why;
  EXPECT_TRUE(r.sup.px4_ready(r.now, &why));
  for (int i = 0; i < 120; ++i) r.step();  // 1.2 s without a status
  EXPECT_FALSE(r.sup.setpoints_allowed(r.now));
  EXPECT_TRUE(r.has_event("PX4 silent", true));
  EXPECT_FALSE(r.sup.px4_ready(r.now, &why));
  EXPECT_NE(why.find("silent"), std::string::npos);
}

TEST(OffboardSupervisor, ArmingNeedsPx4HeardAndItsPreflightChecks) {
  Rig r;
  std::string why;
  EXPECT_FALSE(r.sup.px4_ready(r.now, &why));
  EXPECT_NE(why.find("no vehicle_status"), std::string::npos);
  r.px4(status(kArmingStateDisarmed, 0, false));
  EXPECT_FALSE(r.sup.px4_ready(r.now, &why));
  EXPECT_NE(why.find("pre-flight"), std::string::npos);
  r.px4(status(kArmingStateDisarmed, 0, true));
  EXPECT_FALSE(r.sup.px4_ready(r.now, &why)) << "no heartbeat sent yet";
  EXPECT_NE(why.find("warming up"), std::string::npos) << why;
  for (int i = 0; i < 60; ++i) {
    r.step();
    r.px4(status(kArmingStateDisarmed, 0, true));
  }
  EXPECT_TRUE(r.sup.px4_ready(r.now, &why)) << why;
}

// The vehicle base's ARM check includes PX4's readiness, after its own (fresh, ready commands).
TEST(Px4Vehicle, ArmRefusedWithTheReason) {
  SupervisorConfig config;
  OffboardSupervisor sup(config);
  int applied = 0;
  Px4Vehicle vehicle(
      {}, {0.18, 2.5, 0.016}, sup, [&](const NormalisedSetpoint&) { ++applied; }, [] {});
  const uint64_t now = 5'000 * kMs;
  auto r = vehicle.control(vehicle::ControlAction::Arm, "test", now);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("no vehicle_status from PX4"), std::string::npos) << r.reason;
  sup.on_px4_status({kArmingStateDisarmed, 0, false, true}, now);
  sup.step(now);
  const uint64_t later = now + 600 * kMs;  // the heartbeat has streamed for warmup_s
  sup.step(later);
  sup.on_px4_status({kArmingStateDisarmed, 0, false, true}, later);
  r = vehicle.control(vehicle::ControlAction::Arm, "test", later);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("no command from the controller"), std::string::npos) << r.reason;
  vehicle::Command stale;
  stale.state_stamp_ns = later - 200 * kMs;
  stale.controller_ready = true;
  vehicle.submit(stale, later);
  r = vehicle.control(vehicle::ControlAction::Arm, "test", later);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("stale"), std::string::npos) << r.reason;
  vehicle::Command fresh = stale;
  fresh.state_stamp_ns = later;
  vehicle.submit(fresh, later);
  r = vehicle.control(vehicle::ControlAction::Arm, "test", later);
  EXPECT_TRUE(r.accepted) << r.reason;
  fresh.thrust = 4.0;
  EXPECT_TRUE(vehicle::accepted(vehicle.submit(fresh, later)));
  EXPECT_EQ(applied, 1);
}

}  // namespace
}  // namespace pf::px4
