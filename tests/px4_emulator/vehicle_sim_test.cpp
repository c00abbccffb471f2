// The simulated vehicle below the commander: idle, offboard thrust/torque, the failsafe landing.
#include "px4_emulator/vehicle_sim.hpp"

#include <gtest/gtest.h>

using namespace pf::px4emu;

namespace {

constexpr std::uint64_t kT0 = 1'700'000'000'000'000ull;
constexpr double kDt = 0.002;
constexpr std::uint64_t kStepUs = 2000;

VehicleCommand command(std::uint32_t id, float p1 = 0, float p2 = 0) {
  VehicleCommand c;
  c.command = id;
  c.param1 = p1;
  c.param2 = p2;
  c.target_system = 1;
  c.target_component = 1;
  return c;
}

OffboardControlMode heartbeat() {
  OffboardControlMode m;
  m.thrust_and_torque = true;
  return m;
}

struct Rig {
  explicit Rig(VehicleSimConfig cfg = {}, CommanderParams p = {}) : commander(p), sim(cfg) {}
  // Steps for `seconds`; heartbeats at 10 Hz while `heartbeats`.
  void run(double seconds, bool heartbeats = true) {
    const auto n = static_cast<std::uint64_t>(seconds / kDt);
    for (std::uint64_t i = 0; i < n; ++i) {
      now += kStepUs;
      if (heartbeats && (now - kT0) % 100'000 == 0) commander.on_offboard_control_mode(heartbeat(), now);
      last = sim.step(commander, now, kDt);
    }
  }
  void arm_offboard() {
    commander.on_offboard_control_mode(heartbeat(), now);
    ASSERT_EQ(commander.on_command(command(cmd::kDoSetMode, 1, 6), now)->result, result::kAccepted);
    ASSERT_EQ(commander.on_command(command(cmd::kComponentArmDisarm, 1), now)->result, result::kAccepted);
  }
  Commander commander;
  VehicleSim sim;
  std::uint64_t now = kT0;
  StepOutcome last;
};

}  // namespace

TEST(Px4VehicleSim, IdlesDisarmedOnTheGround) {
  Rig r;
  r.run(1.0, false);
  EXPECT_EQ(r.last.behaviour, Behaviour::MotorsOff);
  EXPECT_TRUE(r.sim.plant().on_ground());
  EXPECT_TRUE(r.sim.landed());
  EXPECT_DOUBLE_EQ(r.sim.state().position_ned.z(), 0.0);
  for (double u : r.last.allocation.motors) EXPECT_DOUBLE_EQ(u, 0.0);
}

TEST(Px4VehicleSim, OffboardThrustLiftsOffAndTheTruthCarriesItInFlu) {
  Rig r;
  r.arm_offboard();
  r.commander.on_thrust_setpoint({0, 0, -0.5}, r.now);  // 5 N > m g = 4.22 N
  r.run(1.0);
  EXPECT_EQ(r.last.behaviour, Behaviour::Offboard);
  EXPECT_LT(r.sim.state().position_ned.z(), -0.3) << "NED down decreases: it climbs";
  EXPECT_GT(r.sim.plant().state().position.z(), 0.3) << "ENU up";
  EXPECT_NEAR(r.sim.plant().applied().thrust, 5.0, 1e-12);
  EXPECT_FALSE(r.commander.landed());
}

TEST(Px4VehicleSim, TorqueSignsThroughTheFrameChange) {
  Rig r;
  r.arm_offboard();
  r.commander.on_thrust_setpoint({0, 0, -0.6}, r.now);
  r.run(0.5);  // airborne first: on the ground torques do nothing
  r.commander.on_torque_setpoint({0.01, 0.02, 0.03}, r.now);
  r.run(0.05);
  const NedState s = r.sim.state();
  EXPECT_GT(s.omega_frd.x(), 0.0);
  EXPECT_GT(s.omega_frd.y(), 0.0);
  EXPECT_GT(s.omega_frd.z(), 0.0);
  const auto& applied = r.sim.plant().applied().torque_body;  // FLU
  EXPECT_NEAR(applied.x(), 0.01 * 2 * 0.18 * 2.5, 1e-12);
  EXPECT_NEAR(applied.y(), -0.02 * 2 * 0.18 * 2.5, 1e-12);
  EXPECT_NEAR(applied.z(), -0.03 * 4 * 0.016 * 2.5, 1e-12);
}

TEST(Px4VehicleSim, HeartbeatLossLandsLevelAndDisarms) {
  VehicleSimConfig cfg;
  cfg.initial_position_ned = {1.0, -2.0, 0.0};
  cfg.initial_yaw_deg = 30.0;
  Rig r(cfg);
  r.arm_offboard();
  r.commander.on_thrust_setpoint({0, 0, -0.5}, r.now);
  r.run(1.2);                                                            // climb ~1.5 m
  r.commander.on_thrust_setpoint({0, 0, -0.4306 * 9.81 / 10.0}, r.now);  // about hover
  r.run(0.3);
  const double height = -r.sim.state().position_ned.z();
  ASSERT_GT(height, 1.0);
  r.run(1.5, false);  // heartbeat stops: failsafe after 1 s
  EXPECT_EQ(r.commander.nav_state(), nav::kAutoLand);
  EXPECT_TRUE(r.commander.failsafe());
  r.run(1.0, false);
  EXPECT_NEAR(r.sim.state().velocity_ned.z(), 0.7, 0.1) << "descending at the land speed";
  r.run(12.0, false);
  EXPECT_EQ(r.sim.plant().touchdowns(), 1u);
  EXPECT_LT(r.sim.plant().max_touchdown_speed_mps(), 0.9);
  EXPECT_FALSE(r.commander.armed()) << "auto-disarm after COM_DISARM_LAND";
  EXPECT_EQ(r.commander.latest_disarming_reason(), reason::kAutoDisarmLand);
  const NedState s = r.sim.state();
  EXPECT_NEAR(s.position_ned.x(), 1.0, 0.3);
  EXPECT_NEAR(s.position_ned.y(), -2.0, 0.3);
  EXPECT_NEAR(yaw_ned(s.q_ned_frd), 30.0 * M_PI / 180.0, 0.05);
}
