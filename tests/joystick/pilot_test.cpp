// The pilot without DDS or a device: events in, set-points, claims and arming actions out.
#include "joystick/pilot.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "joystick/joystick_config.hpp"
#include "test_files.hpp"

namespace pf::joystick {
namespace {

constexpr double kDt = 0.02;  // 50 Hz

JsEvent axis(uint8_t number, int16_t value, bool init = false) {
  return {0, value, static_cast<uint8_t>(0x02 | (init ? 0x80 : 0)), number};
}
JsEvent button(uint8_t number, bool pressed, bool init = false) {
  return {0, static_cast<int16_t>(pressed ? 1 : 0), static_cast<uint8_t>(0x01 | (init ? 0x80 : 0)), number};
}

class PilotTest : public ::testing::Test {
 protected:
  PilotTest() : mapping_(load_mapping("dualshock3")), pilot_(mapping_, config()) {}
  static PilotConfig config() {
    PilotConfig c;
    c.workspace.min = {-1.0, -1.0, 0.0};
    c.workspace.max = {1.0, 1.0, 2.0};
    c.workspace.margin = 0.2;
    return c;
  }
  uint8_t button_of(Button b) const {
    return static_cast<uint8_t>(mapping_.buttons[static_cast<std::size_t>(b)]);
  }
  uint8_t axis_of(Axis a) const {
    return static_cast<uint8_t>(mapping_.axes[static_cast<std::size_t>(a)].index);
  }
  // The forward stick at `value` in [-1, 1] as the pilot reads it (the mapping inverts it on the wire).
  int16_t forward_raw(double value) const {
    const bool invert = mapping_.axes[static_cast<std::size_t>(Axis::Forward)].invert;
    return static_cast<int16_t>(std::lround(value * 32767.0 * (invert ? -1 : 1)));
  }
  void connect_centred() {
    pilot_.on_connected();
    for (uint8_t a = 0; a < 6; ++a) pilot_.on_event(axis(a, 0, true));
    for (uint8_t b = 0; b < 17; ++b) pilot_.on_event(button(b, false, true));
    pilot_.step(kDt);  // the centred sticks are enabled at the next step
  }
  void press(Button b) {
    pilot_.on_event(button(button_of(b), true));
    pilot_.on_event(button(button_of(b), false));
  }
  PilotStep run(double seconds) {
    PilotStep last;
    for (int i = 0; i < static_cast<int>(std::lround(seconds / kDt)); ++i) last = pilot_.step(kDt);
    return last;
  }

  GamepadMapping mapping_;
  JoystickPilot pilot_;
};

TEST_F(PilotTest, NoSetpointUntilAStartPointIsKnownThenItStartsThere) {
  connect_centred();
  EXPECT_FALSE(pilot_.step(kDt).setpoint);
  pilot_.set_vehicle_pose({0.3, -0.2, 0.0}, 0.5);
  const auto s = pilot_.step(kDt);
  ASSERT_TRUE(s.setpoint);
  EXPECT_TRUE(s.claim);
  EXPECT_NEAR(s.setpoint->position.x(), 0.3, 1e-12);
  EXPECT_NEAR(s.setpoint->position.y(), -0.2, 1e-12);
  EXPECT_NEAR(s.setpoint->yaw, 0.5, 1e-12);
}

TEST_F(PilotTest, ButtonsFireOnTheirRisingEdgeAndNotFromTheInitState) {
  pilot_.on_connected();
  pilot_.on_event(button(button_of(Button::Arm), true, true));  // held while plugging in
  EXPECT_TRUE(pilot_.take_actions().empty());
  pilot_.on_event(button(button_of(Button::Arm), false));
  EXPECT_TRUE(pilot_.take_actions().empty());
  pilot_.on_event(button(button_of(Button::Arm), true));
  EXPECT_EQ(pilot_.take_actions(), std::vector<Action>{Action::Arm});
  pilot_.on_event(button(button_of(Button::Arm), true));  // no release in between: no second edge
  EXPECT_TRUE(pilot_.take_actions().empty());
}

TEST_F(PilotTest, KillWorksInEveryState) {
  // Not centred, the mission in command, nothing known: KILL still goes out.
  PilotConfig c = config();
  c.start_with = Owner::Mission;
  JoystickPilot pilot(mapping_, c);
  pilot.on_connected();
  pilot.on_event(axis(axis_of(Axis::Forward), 30000, true));
  pilot.on_event(button(button_of(Button::Kill), false, true));
  pilot.on_event(button(button_of(Button::Kill), true));
  EXPECT_EQ(pilot.take_actions(), std::vector<Action>{Action::Kill});
  EXPECT_FALSE(pilot.sticks_enabled());
}

TEST_F(PilotTest, ReconnectedOffCentreIsIgnoredUntilCentred) {
  pilot_.set_vehicle_pose({0, 0, 1}, 0);
  connect_centred();
  run(0.1);
  pilot_.on_lost();
  pilot_.on_connected();
  for (uint8_t a = 0; a < 6; ++a) {
    pilot_.on_event(axis(a, a == axis_of(Axis::Forward) ? forward_raw(0.8) : int16_t{0}, true));
  }
  const double x0 = pilot_.step(kDt).setpoint->position.x();
  EXPECT_EQ(run(1.0).setpoint->position.x(), x0) << "an off-centre stick after a replug moved the set-point";
  EXPECT_FALSE(pilot_.sticks_enabled());
  pilot_.on_event(axis(axis_of(Axis::Forward), 0));
  run(kDt);
  EXPECT_TRUE(pilot_.sticks_enabled());
  pilot_.on_event(axis(axis_of(Axis::Forward), forward_raw(1.0)));
  EXPECT_GT(run(1.0).setpoint->position.x(), x0 + 0.3);
}

TEST_F(PilotTest, AStateSplitOverSeveralReadsIsNotTakenForCentred) {
  pilot_.set_vehicle_pose({0, 0, 1}, 0);
  pilot_.on_connected();
  // The INIT records up to the forward axis's arrive, a step runs, then the rest (stick deflected).
  for (uint8_t a = 0; a < axis_of(Axis::Forward); ++a) pilot_.on_event(axis(a, 0, true));
  const double x0 = pilot_.step(kDt).setpoint->position.x();
  EXPECT_FALSE(pilot_.sticks_enabled());
  pilot_.on_event(axis(axis_of(Axis::Forward), forward_raw(0.8), true));
  EXPECT_EQ(run(1.0).setpoint->position.x(), x0);
  EXPECT_FALSE(pilot_.sticks_enabled());
}

TEST_F(PilotTest, LostDeviceBrakesToAStopAndHolds) {
  pilot_.set_vehicle_pose({-0.5, 0, 1}, 0);
  connect_centred();
  pilot_.on_event(axis(axis_of(Axis::Forward), forward_raw(1.0)));
  const double moving_x = run(0.5).setpoint->position.x();
  pilot_.on_lost();
  const double after_brake = run(1.0).setpoint->position.x();
  EXPECT_GT(after_brake, moving_x);
  EXPECT_LT(after_brake - moving_x, 0.35);  // 1 m/s at 2 m/s^2: 0.25 m
  EXPECT_EQ(run(1.0).setpoint->position.x(), after_brake);
  EXPECT_EQ(pilot_.sticks().forward, 0.0);
}

TEST_F(PilotTest, TakeoffAndLandReachTheirHeights) {
  pilot_.set_vehicle_pose({0, 0, 0}, 0);
  connect_centred();
  press(Button::Takeoff);
  EXPECT_NEAR(run(4.0).setpoint->position.z(), 1.0, 1e-9);
  press(Button::Land);
  EXPECT_NEAR(run(4.0).setpoint->position.z(), 0.0, 1e-9);
  bool said_takeoff = false;
  for (const auto& n : pilot_.take_notices()) said_takeoff |= n.find("take-off to z") != std::string::npos;
  EXPECT_TRUE(said_takeoff);
}

TEST_F(PilotTest, StickTakesCommandFromTheMissionWhereItsSetpointIsAndSourceGivesItBack) {
  PilotConfig c = config();
  c.start_with = Owner::Mission;
  JoystickPilot pilot(mapping_, c);
  pilot.on_connected();
  for (uint8_t a = 0; a < 6; ++a) pilot.on_event(axis(a, 0, true));
  for (uint8_t b = 0; b < 17; ++b) pilot.on_event(button(b, false, true));
  pilot.set_vehicle_pose({0.05, 0, 0.98}, 0);
  control::Reference mission;
  mission.position = {0, 0, 1};
  pilot.set_reference_in_force(mission);
  auto s = pilot.step(kDt);
  EXPECT_FALSE(s.claim);
  EXPECT_EQ(pilot.owner(), Owner::Mission);
  pilot.on_event(axis(axis_of(Axis::Forward), forward_raw(1.0)));
  s = pilot.step(kDt);
  EXPECT_TRUE(s.claim);
  EXPECT_EQ(pilot.owner(), Owner::Joystick);
  // From the mission's set-point (not the pose), moving by at most one step.
  EXPECT_NEAR(s.setpoint->position.y(), 0.0, 1e-12);
  EXPECT_NEAR(s.setpoint->position.z(), 1.0, 1e-12);
  EXPECT_LE(s.setpoint->position.x(), 1.0 * kDt + 1e-12);
  pilot.on_event(axis(axis_of(Axis::Forward), 0));
  pilot.on_event(button(button_of(Button::Source), true));
  s = pilot.step(kDt);
  EXPECT_FALSE(s.claim);
  EXPECT_EQ(pilot.owner(), Owner::Mission);
}

TEST_F(PilotTest, NothingKnownMeansNoCommandTakenAndItSaysWhy) {
  PilotConfig c = config();
  c.start_with = Owner::Mission;
  JoystickPilot pilot(mapping_, c);
  pilot.on_connected();
  pilot.on_event(button(button_of(Button::Takeoff), false, true));
  pilot.on_event(button(button_of(Button::Takeoff), true));
  EXPECT_EQ(pilot.owner(), Owner::Mission);
  const auto notices = pilot.take_notices();
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_NE(notices[0].find("no set-point or pose known"), std::string::npos) << notices[0];
}

TEST(JoystickConfig, ShippedFileLoadsAndMatchesTheDefaults) {
  const auto c = load_joystick_config(pf::test::source("services/joystick/joystick.yaml"));
  const JoystickServiceConfig d;
  EXPECT_EQ(c.device, d.device);
  EXPECT_EQ(c.mapping, d.mapping);
  EXPECT_EQ(c.rate_hz, d.rate_hz);
  EXPECT_EQ(c.priority, d.priority);
  EXPECT_EQ(c.pilot.limits.max_speed_xy, d.pilot.limits.max_speed_xy);
  EXPECT_EQ(c.pilot.workspace.max, d.pilot.workspace.max);
  EXPECT_EQ(c.pilot.start_with, d.pilot.start_with);
}

TEST(JoystickConfig, BadValuesAreRefusedWithTheFileAndKey) {
  auto message = [](const std::string& yaml) {
    try {
      parse_joystick_config(yaml, "js.yaml");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message("rate: 50\n").find("js.yaml"), std::string::npos);
  EXPECT_NE(message("rate: 50\n").find("rate"), std::string::npos);
  EXPECT_NE(message("limits: {max_speed_xy: .nan}\n").find("limits.max_speed_xy"), std::string::npos);
  EXPECT_NE(message("start_with: gamepad\n").find("start_with"), std::string::npos);
  EXPECT_NE(message("takeoff_height_m: 5\n").find("takeoff_height_m"), std::string::npos);
  EXPECT_NE(message("workspace: {min: [0, 0, 0], max: [0.3, 1, 1], margin: 0.2}\n").find("workspace"),
            std::string::npos);
}

}  // namespace
}  // namespace pf::joystick
