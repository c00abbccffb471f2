#include "px4_emulator/commander.hpp"

#include <gtest/gtest.h>

#include "px4_emulator/report.hpp"

using namespace pf::px4emu;

namespace {

constexpr std::uint64_t kT0 = 1'700'000'000'000'000ull;  // a CLOCK_REALTIME-like µs value
constexpr std::uint64_t kMs = 1000;

OffboardControlMode heartbeat(bool thrust_and_torque = true) {
  OffboardControlMode m;
  m.thrust_and_torque = thrust_and_torque;
  return m;
}

VehicleCommand command(std::uint32_t id, float p1 = 0, float p2 = 0, float p3 = 0) {
  VehicleCommand c;
  c.command = id;
  c.param1 = p1;
  c.param2 = p2;
  c.param3 = p3;
  c.target_system = 1;
  c.target_component = 1;
  c.source_system = 42;
  c.source_component = 7;
  c.from_external = true;
  return c;
}

std::uint8_t send(Commander& c, const VehicleCommand& cmd, std::uint64_t t) {
  auto ack = c.on_command(cmd, t);
  EXPECT_TRUE(ack.has_value());
  return ack ? ack->result : 255;
}

// Heartbeat at 10 Hz on the ground from kT0 up to `until`, ticking every ms.
void stream(Commander& c, std::uint64_t from, std::uint64_t until, bool landed = true) {
  for (std::uint64_t t = from; t <= until; t += kMs) {
    if ((t - kT0) % (100 * kMs) == 0) c.on_offboard_control_mode(heartbeat(), t);
    c.tick(t, landed);
  }
}

Commander armed_in_offboard(CommanderParams p = {}) {
  Commander c(p);
  stream(c, kT0, kT0 + 500 * kMs);
  EXPECT_EQ(send(c, command(cmd::kDoSetMode, 1, 6), kT0 + 500 * kMs), result::kAccepted);
  EXPECT_EQ(send(c, command(cmd::kComponentArmDisarm, 1), kT0 + 500 * kMs), result::kAccepted);
  return c;
}

}  // namespace

TEST(Px4Commander, BootsDisarmedInPosctl) {
  Commander c({});
  EXPECT_EQ(c.arming_state(), kArmingDisarmed);
  EXPECT_EQ(c.nav_state(), nav::kPosctl);
  EXPECT_FALSE(c.failsafe());
  EXPECT_EQ(c.behaviour(), Behaviour::MotorsOff);
  EXPECT_FALSE(c.offboard_available(kT0));
}

TEST(Px4Commander, OffboardNeedsAFreshHeartbeatWithATrueFlag) {
  Commander c({});
  c.on_offboard_control_mode(heartbeat(false), kT0);
  EXPECT_FALSE(c.offboard_available(kT0));
  EXPECT_EQ(send(c, command(cmd::kDoSetMode, 1, 6), kT0), result::kTemporarilyRejected);
  c.on_offboard_control_mode(heartbeat(true), kT0 + 10 * kMs);
  EXPECT_TRUE(c.offboard_available(kT0 + 1009 * kMs));
  EXPECT_FALSE(c.offboard_available(kT0 + 1010 * kMs));  // COM_OF_LOSS_T = 1 s, judged by receive time
  EXPECT_EQ(send(c, command(cmd::kDoSetMode, 1, 6), kT0 + 1500 * kMs), result::kTemporarilyRejected);
  c.on_offboard_control_mode(heartbeat(true), kT0 + 1600 * kMs);
  EXPECT_EQ(send(c, command(cmd::kDoSetMode, 1, 6), kT0 + 1600 * kMs), result::kAccepted);
  EXPECT_EQ(c.nav_state(), nav::kOffboard);
  EXPECT_EQ(c.stats().heartbeats, 3u);
  EXPECT_EQ(c.stats().heartbeats_without_flag, 1u);
  ASSERT_EQ(c.stats().offboard_entries.size(), 1u);
  EXPECT_EQ(c.stats().offboard_entries[0].via, "DO_SET_MODE");
}

TEST(Px4Commander, CommandsForAnotherSystemAreNotAnswered) {
  Commander c({});
  auto cmd = command(cmd::kComponentArmDisarm, 1);
  cmd.target_system = 2;
  EXPECT_FALSE(c.on_command(cmd, kT0).has_value());
  cmd.target_system = 1;
  cmd.target_component = 5;
  EXPECT_FALSE(c.on_command(cmd, kT0).has_value());
  EXPECT_EQ(c.stats().commands_other_target, 2u);
  cmd.target_component = 0;  // all components
  EXPECT_TRUE(c.on_command(cmd, kT0).has_value());
}

TEST(Px4Commander, AckAddressesTheSender) {
  Commander c({});
  auto ack = c.on_command(command(cmd::kNavLand), kT0 + 5);
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->command, cmd::kNavLand);
  EXPECT_EQ(ack->result, result::kAccepted);
  EXPECT_EQ(ack->target_system, 42);
  EXPECT_EQ(ack->target_component, 7);
  EXPECT_EQ(ack->timestamp, kT0 + 5);
  EXPECT_EQ(c.nav_state(), nav::kAutoLand);
  EXPECT_EQ(send(c, command(12345), kT0), result::kUnsupported);
}

TEST(Px4Commander, ArmingNeedsOffboardWithSignal) {
  Commander c({});
  EXPECT_EQ(send(c, command(cmd::kComponentArmDisarm, 1), kT0), result::kDenied);
  stream(c, kT0, kT0 + 200 * kMs);
  EXPECT_EQ(send(c, command(cmd::kComponentArmDisarm, 1), kT0 + 200 * kMs), result::kDenied);  // still POSCTL
  EXPECT_EQ(send(c, command(cmd::kDoSetMode, 1, 6), kT0 + 200 * kMs), result::kAccepted);
  EXPECT_EQ(send(c, command(cmd::kComponentArmDisarm, 1), kT0 + 200 * kMs), result::kAccepted);
  EXPECT_TRUE(c.armed());
  EXPECT_EQ(c.latest_arming_reason(), reason::kCommandExternal);
  EXPECT_EQ(c.armed_time_us(), kT0 + 200 * kMs);
  EXPECT_EQ(c.behaviour(), Behaviour::Offboard);
  EXPECT_EQ(send(c, command(cmd::kComponentArmDisarm, 1), kT0 + 200 * kMs), result::kAccepted);  // no-op
  ASSERT_EQ(c.stats().arming_changes.size(), 1u);
  EXPECT_EQ(send(c, command(cmd::kComponentArmDisarm, 3), kT0), result::kDenied);
}

TEST(Px4Commander, SetpointsHeldOnlyWhileArmedInOffboard) {
  Commander c({});
  stream(c, kT0, kT0 + 100 * kMs);
  EXPECT_EQ(c.on_thrust_setpoint({0, 0, -0.5}, kT0 + 100 * kMs), Commander::SetpointUse::NotOffboardArmed);
  EXPECT_EQ(c.stats().first_ignored_setpoint_us, kT0 + 100 * kMs);
  send(c, command(cmd::kDoSetMode, 1, 6), kT0 + 100 * kMs);
  EXPECT_EQ(c.on_torque_setpoint({0.1, 0, 0}, kT0 + 101 * kMs), Commander::SetpointUse::NotOffboardArmed);
  send(c, command(cmd::kComponentArmDisarm, 1), kT0 + 102 * kMs);
  EXPECT_TRUE(c.thrust_setpoint().isZero()) << "nothing from before arming is held";
  EXPECT_EQ(c.on_thrust_setpoint({0, 0, -0.5}, kT0 + 103 * kMs), Commander::SetpointUse::Applied);
  EXPECT_EQ(c.on_torque_setpoint({0.1, 0, 0}, kT0 + 103 * kMs), Commander::SetpointUse::Applied);
  // Zero-order hold: no freshness check on the setpoints themselves.
  stream(c, kT0 + 104 * kMs, kT0 + 900 * kMs, false);
  EXPECT_DOUBLE_EQ(c.thrust_setpoint().z(), -0.5);
  EXPECT_DOUBLE_EQ(c.torque_setpoint().x(), 0.1);
  const auto& s = c.stats();
  EXPECT_EQ(s.thrust.received, 2u);
  EXPECT_EQ(s.thrust.applied, 1u);
  EXPECT_EQ(s.thrust.ignored_not_offboard_armed, 1u);
  EXPECT_EQ(s.torque.ignored_not_offboard_armed, 1u);
}

TEST(Px4Commander, OtherControlModesDoNotUseThrustTorque) {
  Commander c({});
  OffboardControlMode m = heartbeat();
  m.position = true;  // first true flag wins: position control owns the setpoints
  c.on_offboard_control_mode(m, kT0);
  send(c, command(cmd::kDoSetMode, 1, 6), kT0);
  send(c, command(cmd::kComponentArmDisarm, 1), kT0);
  EXPECT_EQ(c.on_thrust_setpoint({0, 0, -0.5}, kT0), Commander::SetpointUse::ControlMode);
  EXPECT_EQ(c.behaviour(), Behaviour::Hold);
  OffboardControlMode old;  // v1.14's actuator flag selects the allocator
  old.actuator = true;
  c.on_offboard_control_mode(old, kT0 + 1);
  EXPECT_EQ(c.on_thrust_setpoint({0, 0, -0.5}, kT0 + 1), Commander::SetpointUse::Applied);
}

TEST(Px4Commander, HeartbeatLossInOffboardFailsafesToLandOnce) {
  Commander c = armed_in_offboard();
  stream(c, kT0 + 501 * kMs, kT0 + 2000 * kMs, false);  // last heartbeat at kT0 + 2000 ms, in the air
  const std::uint64_t last = kT0 + 2000 * kMs;
  std::uint64_t left = 0;
  for (std::uint64_t t = last + kMs; t <= last + 3000 * kMs; t += kMs) {
    c.tick(t, false);
    if (!left && c.nav_state() != nav::kOffboard) left = t;
  }
  ASSERT_NE(left, 0u);
  EXPECT_EQ(left, last + 1000 * kMs);  // COM_OF_LOSS_T after the last heartbeat
  EXPECT_EQ(c.nav_state(), nav::kAutoLand);
  EXPECT_EQ(c.nav_state_user_intention(), nav::kOffboard);
  EXPECT_TRUE(c.failsafe());
  EXPECT_TRUE(c.armed());
  EXPECT_EQ(c.behaviour(), Behaviour::Land);
  ASSERT_EQ(c.stats().offboard_exits.size(), 1u);
  EXPECT_NEAR(c.stats().offboard_exits[0].heartbeat_age_s, 1.0, 1e-9);
  EXPECT_EQ(c.stats().offboard_exits[0].to_nav_state, nav::kAutoLand);
  // Setpoints now ignored.
  EXPECT_EQ(c.on_thrust_setpoint({0, 0, -0.6}, last + 3001 * kMs), Commander::SetpointUse::NotOffboardArmed);
  // Landed: auto-disarm after COM_DISARM_LAND (2 s).
  const std::uint64_t touchdown = last + 4000 * kMs;
  for (std::uint64_t t = touchdown; t <= touchdown + 2500 * kMs && c.armed(); t += kMs) c.tick(t, true);
  EXPECT_FALSE(c.armed());
  EXPECT_EQ(c.latest_disarming_reason(), reason::kAutoDisarmLand);
  EXPECT_FALSE(c.failsafe());
  EXPECT_EQ(c.stats().arming_changes.back().time_us, touchdown + 2000 * kMs);
}

TEST(Px4Commander, FailsafeActionIsConfigurable) {
  CommanderParams p;
  p.failsafe_action = FailsafeAction::Terminate;
  Commander c = armed_in_offboard(p);
  c.tick(kT0 + 5000 * kMs, false);
  EXPECT_EQ(c.nav_state(), nav::kTermination);
  EXPECT_EQ(c.behaviour(), Behaviour::MotorsOff);
  p.failsafe_action = FailsafeAction::Hold;
  Commander h = armed_in_offboard(p);
  h.tick(kT0 + 5000 * kMs, false);
  EXPECT_EQ(h.nav_state(), nav::kAutoLoiter);
  EXPECT_EQ(h.behaviour(), Behaviour::Hold);
}

TEST(Px4Commander, LossWhileDisarmedFallsBackWithoutFailsafe) {
  Commander c({});
  stream(c, kT0, kT0 + 100 * kMs);
  send(c, command(cmd::kDoSetMode, 1, 6), kT0 + 100 * kMs);
  c.tick(kT0 + 1200 * kMs, true);
  EXPECT_EQ(c.nav_state(), nav::kPosctl);
  EXPECT_FALSE(c.failsafe());
  ASSERT_EQ(c.stats().offboard_exits.size(), 1u);
}

TEST(Px4Commander, DisarmInTheAirNeedsForce) {
  Commander c = armed_in_offboard();
  stream(c, kT0 + 501 * kMs, kT0 + 800 * kMs, false);  // took off
  EXPECT_EQ(send(c, command(cmd::kComponentArmDisarm, 0), kT0 + 800 * kMs), result::kDenied);
  EXPECT_TRUE(c.armed());
  EXPECT_EQ(send(c, command(cmd::kComponentArmDisarm, 0, 21196), kT0 + 800 * kMs), result::kAccepted);
  EXPECT_FALSE(c.armed());
  EXPECT_EQ(c.behaviour(), Behaviour::MotorsOff);
}

TEST(Px4Commander, DisarmOnTheGroundAndPreflightTimeout) {
  Commander c = armed_in_offboard();
  EXPECT_EQ(send(c, command(cmd::kComponentArmDisarm, 0), kT0 + 600 * kMs), result::kAccepted);
  CommanderParams p;
  p.com_disarm_prflt_s = 3.0;
  Commander d = armed_in_offboard(p);
  stream(d, kT0 + 501 * kMs, kT0 + 3600 * kMs, true);
  EXPECT_FALSE(d.armed());
  EXPECT_EQ(d.latest_disarming_reason(), reason::kAutoDisarmPreflight);
}

TEST(Px4Commander, TerminationLatches) {
  Commander c = armed_in_offboard();
  stream(c, kT0 + 501 * kMs, kT0 + 600 * kMs, false);
  EXPECT_EQ(send(c, command(cmd::kDoFlightTermination, 1), kT0 + 600 * kMs), result::kAccepted);
  EXPECT_EQ(c.nav_state(), nav::kTermination);
  EXPECT_EQ(c.behaviour(), Behaviour::MotorsOff);
  EXPECT_EQ(send(c, command(cmd::kDoSetMode, 1, 6), kT0 + 600 * kMs), result::kDenied);
  EXPECT_EQ(send(c, command(cmd::kComponentArmDisarm, 0), kT0 + 600 * kMs), result::kAccepted)
      << "a terminated vehicle may be disarmed in the air";
}

TEST(Px4Commander, SetNavStateAndOtherModes) {
  Commander c = armed_in_offboard();
  EXPECT_EQ(send(c, command(cmd::kSetNavState, 18), kT0 + 600 * kMs), result::kAccepted);
  EXPECT_EQ(c.nav_state(), nav::kAutoLand);
  ASSERT_EQ(c.stats().offboard_exits.size(), 1u);
  EXPECT_EQ(c.stats().offboard_exits[0].reason, "SET_NAV_STATE");
  EXPECT_EQ(send(c, command(cmd::kSetNavState, 14), kT0 + 600 * kMs), result::kAccepted);
  EXPECT_EQ(c.nav_state(), nav::kOffboard);
  EXPECT_EQ(send(c, command(cmd::kSetNavState, 7), kT0), result::kUnsupported);
  EXPECT_EQ(send(c, command(cmd::kDoSetMode, 1, 4, 6), kT0 + 600 * kMs), result::kAccepted);  // AUTO.LAND
  EXPECT_EQ(c.nav_state(), nav::kAutoLand);
  EXPECT_EQ(send(c, command(cmd::kDoSetMode, 0, 6), kT0), result::kUnsupported);
}

TEST(Px4Commander, VersionBumpsOnEveryStatusChange) {
  Commander c({});
  const auto v0 = c.version();
  stream(c, kT0, kT0 + 100 * kMs);
  EXPECT_EQ(c.version(), v0);
  send(c, command(cmd::kDoSetMode, 1, 6), kT0 + 100 * kMs);
  const auto v1 = c.version();
  EXPECT_GT(v1, v0);
  send(c, command(cmd::kComponentArmDisarm, 1), kT0 + 100 * kMs);
  EXPECT_GT(c.version(), v1);
}

TEST(Px4Report, CommanderJsonHasTheKeysTestsRead) {
  Commander c = armed_in_offboard();
  c.on_thrust_setpoint({0, 0, -0.5}, kT0 + 600 * kMs);
  const auto j = commander_json(c, kT0 + 600 * kMs);
  for (const char* key : {"nav_state", "arming_state", "failsafe", "offboard_available", "heartbeat_age_s",
                          "heartbeats", "setpoints", "commands", "offboard", "arming_changes", "behaviour"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["nav_state"], 14);
  EXPECT_EQ(j["setpoints"]["applied"], 1);
  EXPECT_EQ(j["commands"]["by_command"]["400"]["ACCEPTED"], 1);
  EXPECT_EQ(j["offboard"]["entries"].size(), 1u);
  EXPECT_TRUE(j["setpoints"]["first_ignored_time_us"].is_null());
}

TEST(Px4Report, RateMeter) {
  RateMeter r(2.0);
  for (int i = 0; i < 100; ++i) r.add(kT0 + static_cast<std::uint64_t>(i) * 20 * kMs);  // 50 Hz
  EXPECT_NEAR(r.rate_hz(kT0 + 1980 * kMs), 50.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.rate_hz(kT0 + 10'000 * kMs), 0.0);
}
