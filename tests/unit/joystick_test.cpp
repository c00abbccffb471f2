// Decoding, gamepad state, mappings, stick shaping and button edges of pf_joystick.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "config/data_path.hpp"
#include "config/yaml_config.hpp"
#include "joystick/gamepad_state.hpp"
#include "joystick/js_event.hpp"
#include "joystick/mapping.hpp"
#include "joystick/rising_edge.hpp"
#include "joystick/stick_shaping.hpp"

using namespace pf;
using namespace pf::joystick;

namespace {

std::optional<JsEvent> decode(std::array<uint8_t, kJsEventSize> bytes) {
  return decode_js_event(bytes.data());
}

JsEvent axis_event(uint8_t number, int16_t value) { return JsEvent{0, value, kJsTypeAxis, number}; }
JsEvent button_event(uint8_t number, bool pressed) {
  return JsEvent{0, static_cast<int16_t>(pressed ? 1 : 0), kJsTypeButton, number};
}

std::string error_of(const std::string& yaml) {
  try {
    parse_mapping(yaml, "pad.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

constexpr const char* kAxesOk = "axes: {forward: {index: 4, invert: true}, left: {index: 3}}\n";

}  // namespace

TEST(JsEvent, DecodesAnAxisRecordLittleEndian) {
  const auto e = decode({0x78, 0x56, 0x34, 0x12, 0x01, 0x80, 0x02, 0x03});
  ASSERT_TRUE(e);
  EXPECT_EQ(e->time_ms, 0x12345678u);
  EXPECT_EQ(e->value, -32767);
  EXPECT_EQ(e->number, 3);
  EXPECT_TRUE(e->is_axis());
  EXPECT_FALSE(e->is_button());
  EXPECT_FALSE(e->is_init());

  const auto positive = decode({0, 0, 0, 0, 0xff, 0x7f, 0x02, 0});
  ASSERT_TRUE(positive);
  EXPECT_EQ(positive->value, 32767);
}

TEST(JsEvent, DecodesButtonsAndTheInitFlag) {
  const auto init = decode({10, 0, 0, 0, 1, 0, 0x81, 5});
  ASSERT_TRUE(init);
  EXPECT_TRUE(init->is_button());
  EXPECT_TRUE(init->is_init());
  EXPECT_EQ(init->value, 1);
  EXPECT_EQ(init->number, 5);
  EXPECT_EQ(init->time_ms, 10u);

  const auto init_axis = decode({0, 0, 0, 0, 0, 0x80, 0x82, 2});
  ASSERT_TRUE(init_axis);
  EXPECT_TRUE(init_axis->is_axis());
  EXPECT_TRUE(init_axis->is_init());
  EXPECT_EQ(init_axis->value, -32768);

  const auto release = decode({0, 0, 0, 0, 0, 0, 0x01, 0});
  ASSERT_TRUE(release);
  EXPECT_EQ(release->value, 0);
}

TEST(JsEvent, RefusesBadTypesAndButtonValues) {
  EXPECT_FALSE(decode({0, 0, 0, 0, 0, 0, 0x00, 0}));
  EXPECT_FALSE(decode({0, 0, 0, 0, 0, 0, 0x03, 0}));  // button and axis at once
  EXPECT_FALSE(decode({0, 0, 0, 0, 0, 0, 0x04, 0}));
  EXPECT_FALSE(decode({0, 0, 0, 0, 0, 0, 0x80, 0}));  // INIT alone
  EXPECT_FALSE(decode({0, 0, 0, 0, 0, 0, 0x41, 0}));
  EXPECT_FALSE(decode({0, 0, 0, 0, 2, 0, 0x01, 0}));        // button value 2
  EXPECT_FALSE(decode({0, 0, 0, 0, 0xff, 0xff, 0x81, 0}));  // button value -1
}

TEST(JsEvent, EncodeIsTheInverseOfDecode) {
  const JsEvent e{0xdeadbeef, -1234, kJsTypeAxis | kJsTypeInit, 31};
  const auto bytes = encode_js_event(e);
  EXPECT_EQ(bytes[0], 0xef);
  EXPECT_EQ(bytes[3], 0xde);
  const auto back = decode_js_event(bytes.data());
  ASSERT_TRUE(back);
  EXPECT_EQ(back->time_ms, e.time_ms);
  EXPECT_EQ(back->value, e.value);
  EXPECT_EQ(back->type, e.type);
  EXPECT_EQ(back->number, e.number);
}

TEST(GamepadState, GrowsAsEventsArrive) {
  GamepadState s;
  EXPECT_TRUE(s.apply(axis_event(5, -100)));
  ASSERT_EQ(s.axes.size(), 6u);
  EXPECT_EQ(s.axes[5], -100);
  EXPECT_EQ(s.axes[0], 0);
  EXPECT_TRUE(s.apply(axis_event(2, 7)));
  EXPECT_EQ(s.axes.size(), 6u);
  EXPECT_EQ(s.axes[2], 7);

  EXPECT_TRUE(s.apply(button_event(3, true)));
  ASSERT_EQ(s.buttons.size(), 4u);
  EXPECT_TRUE(s.buttons[3]);
  EXPECT_FALSE(s.buttons[0]);
  EXPECT_TRUE(s.apply(button_event(3, false)));
  EXPECT_FALSE(s.buttons[3]);

  JsEvent init = axis_event(1, 42);
  init.type |= kJsTypeInit;
  EXPECT_TRUE(s.apply(init));
  EXPECT_EQ(s.axes[1], 42);

  s.clear();
  EXPECT_TRUE(s.axes.empty());
  EXPECT_TRUE(s.buttons.empty());
}

TEST(GamepadState, RefusesNumbersBeyondTheBounds) {
  GamepadState s;
  EXPECT_TRUE(s.apply(axis_event(kMaxAxes - 1, 1)));
  EXPECT_EQ(s.axes.size(), kMaxAxes);
  EXPECT_FALSE(s.apply(axis_event(kMaxAxes, 1)));
  EXPECT_FALSE(s.apply(axis_event(255, 1)));
  EXPECT_EQ(s.axes.size(), kMaxAxes);

  EXPECT_TRUE(s.apply(button_event(kMaxButtons - 1, true)));
  EXPECT_EQ(s.buttons.size(), kMaxButtons);
  EXPECT_FALSE(s.apply(button_event(kMaxButtons, true)));
  EXPECT_EQ(s.buttons.size(), kMaxButtons);

  EXPECT_FALSE(s.apply(JsEvent{0, 0, 0x04, 0}));
}

TEST(Mapping, ShippedFilesAllLoad) {
  const std::vector<std::string> names = shipped_mappings();
  EXPECT_EQ(names, (std::vector<std::string>{"dualshock3", "dualshock4", "xbox"}));
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const GamepadMapping m = load_mapping(name);
    EXPECT_EQ(m.name, name);
    for (const AxisBinding& a : m.axes) {
      EXPECT_GE(a.index, 0);
      EXPECT_TRUE(a.invert);  // drivers report stick up and left as negative
    }
    for (int b : m.buttons) EXPECT_GE(b, 0);
  }
}

TEST(Mapping, DualShock3IsModeTwoOnHidSony) {
  const GamepadMapping m = load_mapping("dualshock3");
  EXPECT_EQ(m.binding(Axis::Forward).index, 4);
  EXPECT_EQ(m.binding(Axis::Left).index, 3);
  EXPECT_EQ(m.binding(Axis::Up).index, 1);
  EXPECT_EQ(m.binding(Axis::Yaw).index, 0);
  EXPECT_EQ(m.button_index(Button::Arm), 9);
  EXPECT_EQ(m.button_index(Button::Disarm), 8);
  EXPECT_EQ(m.button_index(Button::Kill), 1);
  EXPECT_EQ(m.button_index(Button::Takeoff), 2);
  EXPECT_EQ(m.button_index(Button::Land), 0);
  EXPECT_EQ(m.button_index(Button::Source), 3);

  const GamepadMapping xbox = load_mapping("xbox");
  EXPECT_EQ(xbox.button_index(Button::Arm), 7);
  EXPECT_EQ(xbox.button_index(Button::Kill), 1);

  // A path works as well as a name.
  const auto path = config::data_dir() / "common/joystick/mappings/dualshock4.yaml";
  EXPECT_EQ(load_mapping(path.string()).button_index(Button::Arm), 9);
  EXPECT_EQ(load_mapping_file(path.string()).name, "dualshock4");
  EXPECT_THROW(load_mapping("no-such-pad"), config::ConfigError);
}

TEST(Mapping, NameDefaultsToTheFileStemAndFunctionsMayBeUnbound) {
  const GamepadMapping m =
      parse_mapping("axes: {up: {index: 1}}\nbuttons: {kill: 2}\n", "some/dir/mypad.yaml");
  EXPECT_EQ(m.name, "mypad");
  EXPECT_EQ(m.binding(Axis::Up).index, 1);
  EXPECT_FALSE(m.binding(Axis::Up).invert);
  EXPECT_EQ(m.binding(Axis::Forward).index, -1);
  EXPECT_EQ(m.button_index(Button::Kill), 2);
  EXPECT_EQ(m.button_index(Button::Arm), -1);
  EXPECT_EQ(parse_mapping(std::string("name: custom\n") + kAxesOk + "buttons: {}\n", "pad.yaml").name,
            "custom");
}

TEST(Mapping, RefusesBadFilesNamingFileAndKey) {
  EXPECT_NE(error_of("axes: {throttle: {index: 1}}\nbuttons: {}\n")
                .find("pad.yaml: axes.throttle: unknown axis function"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kAxesOk) + "buttons: {fire: 1}\n")
                .find("pad.yaml: buttons.fire: unknown button function"),
            std::string::npos);
  EXPECT_NE(error_of("axes: {up: {index: 32}}\nbuttons: {}\n")
                .find("pad.yaml: axes.up.index: value 32 is out of range [0, 31]"),
            std::string::npos);
  EXPECT_NE(error_of("axes: {up: {index: -1}}\nbuttons: {}\n")
                .find("pad.yaml: axes.up.index: value -1 is out of range"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kAxesOk) + "buttons: {kill: 64}\n")
                .find("pad.yaml: buttons.kill: value 64 is out of range [0, 63]"),
            std::string::npos);
  EXPECT_NE(error_of("axes: {up: {index: 1.5}}\nbuttons: {}\n")
                .find("pad.yaml: axes.up.index: expected an integer"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kAxesOk) + "buttons: {kill: two}\n")
                .find("pad.yaml: buttons.kill: expected a number"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kAxesOk) + "buttons: {arm: 1, kill: 1}\n")
                .find("pad.yaml: buttons.kill: button 1 is already bound to arm"),
            std::string::npos);
  EXPECT_NE(error_of("axes: {forward: {index: 3}, left: {index: 3}}\nbuttons: {}\n")
                .find("pad.yaml: axes.left.index: axis 3 is already bound to forward"),
            std::string::npos);
  EXPECT_NE(
      error_of(std::string(kAxesOk) + "buttons: {}\nbutons: {}\n").find("pad.yaml: butons: unknown key"),
      std::string::npos);
  EXPECT_NE(error_of("axes: {up: {index: 1, flip: true}}\nbuttons: {}\n")
                .find("pad.yaml: axes.up.flip: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("axes: {up: {invert: true}}\nbuttons: {}\n")
                .find("pad.yaml: axes.up.index: required key is missing"),
            std::string::npos);
  EXPECT_NE(error_of("axes: {up: {index: 1, invert: maybe}}\nbuttons: {}\n")
                .find("pad.yaml: axes.up.invert: expected true"),
            std::string::npos);
  EXPECT_NE(error_of("buttons: {}\n").find("pad.yaml: axes: required key is missing"), std::string::npos);
  EXPECT_NE(error_of("axes: 3\nbuttons: {}\n").find("pad.yaml: axes: expected a map"), std::string::npos);
}

TEST(Mapping, AxisIsNormalisedAndInverted) {
  GamepadMapping m;
  m.binding(Axis::Forward) = {0, true};
  m.binding(Axis::Left) = {1, false};
  m.binding(Axis::Up) = {7, false};
  m.button_index(Button::Kill) = 2;
  GamepadState s;
  EXPECT_EQ(m.axis(s, Axis::Forward), 0.0);  // not yet seen
  s.apply(axis_event(0, -32767));
  s.apply(axis_event(1, 16384));
  EXPECT_DOUBLE_EQ(m.axis(s, Axis::Forward), 1.0);  // stick pushed away reads negative
  EXPECT_NEAR(m.axis(s, Axis::Left), 0.5, 1e-4);
  EXPECT_EQ(m.axis(s, Axis::Up), 0.0);   // bound to an axis not seen yet
  EXPECT_EQ(m.axis(s, Axis::Yaw), 0.0);  // unbound
  s.apply(axis_event(0, -32768));
  EXPECT_EQ(m.axis(s, Axis::Forward), 1.0);  // clamped
  s.apply(axis_event(1, -32768));
  EXPECT_EQ(m.axis(s, Axis::Left), -1.0);

  EXPECT_FALSE(m.pressed(s, Button::Kill));
  s.apply(button_event(0, true));
  EXPECT_FALSE(m.pressed(s, Button::Kill));  // button 2 not seen yet
  s.apply(button_event(2, true));
  EXPECT_TRUE(m.pressed(s, Button::Kill));
  EXPECT_FALSE(m.pressed(s, Button::Arm));  // unbound
}

TEST(StickShaping, DeadbandAndExpoAtChosenPoints) {
  const AxisShape shape_default;  // deadband 0.1, expo 0.6
  EXPECT_EQ(shape(0.0, shape_default), 0.0);
  EXPECT_EQ(shape(0.05, shape_default), 0.0);
  EXPECT_EQ(shape(0.1, shape_default), 0.0);
  EXPECT_EQ(shape(-0.1, shape_default), 0.0);
  const double just_above = shape(0.1 + 1e-9, shape_default);
  EXPECT_GT(just_above, 0.0);
  EXPECT_LT(just_above, 1e-9);
  // s = 0.4 / 0.9 = 4/9; y = 0.4 s + 0.6 s^3.
  const double s = 4.0 / 9.0;
  EXPECT_NEAR(shape(0.5, shape_default), 0.4 * s + 0.6 * s * s * s, 1e-12);
  EXPECT_NEAR(shape(0.5, shape_default), 0.2304527, 1e-7);
  EXPECT_NEAR(shape(-0.5, shape_default), -0.2304527, 1e-7);
  EXPECT_DOUBLE_EQ(shape(1.0, shape_default), 1.0);
  EXPECT_DOUBLE_EQ(shape(-1.0, shape_default), -1.0);
  EXPECT_DOUBLE_EQ(shape(3.0, shape_default), 1.0);
  EXPECT_DOUBLE_EQ(shape(-3.0, shape_default), -1.0);
  EXPECT_EQ(shape(std::nan(""), shape_default), 0.0);
  EXPECT_EQ(shape(std::numeric_limits<double>::infinity(), shape_default), 0.0);

  EXPECT_DOUBLE_EQ(shape(0.5, {0.0, 0.0}), 0.5);    // linear
  EXPECT_DOUBLE_EQ(shape(0.5, {0.0, 1.0}), 0.125);  // cubic
  EXPECT_DOUBLE_EQ(shape(0.5, {0.0, 2.0}), 0.125);  // expo clamped to 1
  EXPECT_DOUBLE_EQ(shape(0.5, {-1.0, 0.0}), 0.5);   // deadband clamped to 0
  EXPECT_EQ(shape(0.99, {1.0, 0.5}), 0.0);          // all deadband: no division by zero
  EXPECT_DOUBLE_EQ(shape(0.5, {std::nan(""), std::nan("")}), 0.5);
}

TEST(StickShaping, ContinuousAndMonotonic) {
  for (const AxisShape sh :
       {AxisShape{}, AxisShape{0.0, 0.0}, AxisShape{0.0, 1.0}, AxisShape{0.25, 1.0}, AxisShape{0.05, 0.3}}) {
    SCOPED_TRACE(testing::Message() << "deadband " << sh.deadband << " expo " << sh.expo);
    // Steepest slope of the curve: at s = 1, (1 - e + 3 e) / (1 - db).
    const double max_slope = (1.0 + 2.0 * sh.expo) / (1.0 - sh.deadband);
    const double h = 1e-4;
    double previous = shape(-1.0, sh);
    for (int i = 1; i <= 20000; ++i) {
      const double y = shape(-1.0 + i * h, sh);
      ASSERT_GE(y, previous) << "x " << -1.0 + i * h;
      ASSERT_LE(y - previous, max_slope * h + 1e-12) << "x " << -1.0 + i * h;
      previous = y;
    }
    EXPECT_NEAR(shape(sh.deadband + 1e-12, sh), 0.0, 1e-11);
    EXPECT_NEAR(shape(-sh.deadband - 1e-12, sh), 0.0, 1e-11);
  }
}

TEST(RisingEdge, FiresOnceOnPress) {
  RisingEdge edge;
  EXPECT_FALSE(edge.update(false));  // baseline
  EXPECT_TRUE(edge.update(true));
  EXPECT_FALSE(edge.update(true));  // held
  EXPECT_FALSE(edge.update(false));
  EXPECT_TRUE(edge.update(true));
}

TEST(RisingEdge, FirstObservationIsTheBaseline) {
  RisingEdge edge;
  EXPECT_FALSE(edge.update(true));  // held before it was first seen
  EXPECT_FALSE(edge.update(true));
  EXPECT_FALSE(edge.update(false));
  EXPECT_TRUE(edge.update(true));
}

TEST(RisingEdge, ResetSetsANewBaseline) {
  RisingEdge edge;
  edge.update(false);
  edge.reset(true);  // reconnected with the button held
  EXPECT_FALSE(edge.update(true));
  EXPECT_FALSE(edge.update(false));
  EXPECT_TRUE(edge.update(true));

  edge.reset(false);
  EXPECT_TRUE(edge.update(true));

  edge.forget();
  EXPECT_FALSE(edge.update(true));
}

TEST(Mapping, NamesOfFunctions) {
  EXPECT_STREQ(to_string(Axis::Forward), "forward");
  EXPECT_STREQ(to_string(Axis::Yaw), "yaw");
  EXPECT_STREQ(to_string(Button::Takeoff), "takeoff");
  EXPECT_STREQ(to_string(Button::Source), "source");
}
