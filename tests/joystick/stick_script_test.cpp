// The emulator's side: scripts compile to the raw values a pad sends, records have the kernel's
// layout (checked against bytes written out by hand, then against the reader in common/).
#include "joystick_emulate/stick_script.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "joystick/js_event.hpp"
#include "joystick_emulate/fifo_gamepad.hpp"
#include "test_files.hpp"

namespace pf::joystick_emulate {
namespace {

std::string refusal(const std::string& yaml) {
  try {
    parse_stick_script(yaml, "session.yaml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(StickScript, EveryFixtureParses) {
  for (const auto& entry : std::filesystem::directory_iterator(pf::test::source("tests/joystick/fixtures"))) {
    SCOPED_TRACE(entry.path().string());
    const auto s = load_stick_script(entry.path().string());
    EXPECT_FALSE(s.steps.empty());
    for (std::size_t i = 1; i < s.steps.size(); ++i) EXPECT_LE(s.steps[i - 1].t_s, s.steps[i].t_s);
  }
}

TEST(StickScript, NamesBecomeIndicesAndInvertedRawValues) {
  const auto s = parse_stick_script(
      "mapping: dualshock3\npress_s: 0.2\nevents:\n"
      "  - {t: 0, connect: true}\n"
      "  - {t: 1, press: takeoff}\n"
      "  - {t: 1.1, axis: forward, value: 0.5}\n",
      "session.yaml");
  ASSERT_EQ(s.steps.size(), 4u);
  EXPECT_EQ(s.steps[1].kind, ScriptStep::Kind::Button);
  EXPECT_EQ(s.steps[1].number, 2);  // Triangle on hid-sony
  EXPECT_EQ(s.steps[1].value, 1);
  // The forward stick is the right stick's Y (axis 4), pushed away = negative on the wire.
  EXPECT_EQ(s.steps[2].kind, ScriptStep::Kind::Axis);
  EXPECT_EQ(s.steps[2].number, 4);
  EXPECT_EQ(s.steps[2].value, -16384);
  // The press's release, merged in time order.
  EXPECT_EQ(s.steps[3].kind, ScriptStep::Kind::Button);
  EXPECT_DOUBLE_EQ(s.steps[3].t_s, 1.2);
  EXPECT_EQ(s.steps[3].value, 0);
}

TEST(StickScript, MistakesAreRefusedWithFileAndKey) {
  const std::string head = "events:\n  - {t: 0, connect: true}\n";
  std::string m = refusal(head + "  - {t: 1, press: launch}\n");
  EXPECT_NE(m.find("session.yaml"), std::string::npos) << m;
  EXPECT_NE(m.find("launch"), std::string::npos) << m;
  m = refusal(head + "  - {t: 1, axis: throttle, value: 0.5}\n");
  EXPECT_NE(m.find("throttle"), std::string::npos) << m;
  m = refusal(head + "  - {t: 1, axis: up, value: 1.5}\n");
  EXPECT_NE(m.find("value"), std::string::npos) << m;
  m = refusal(head + "  - {t: -1, press: arm}\n");
  EXPECT_NE(m.find(".t"), std::string::npos) << m;
  m = refusal("events:\n  - {t: 2, connect: true}\n  - {t: 1, press: arm}\n");
  EXPECT_NE(m.find("decrease"), std::string::npos) << m;
  m = refusal(head + "  - {t: 1, press: arm, hold: kill}\n");
  EXPECT_NE(m.find("exactly one"), std::string::npos) << m;
  m = refusal("evnts: []\n");
  EXPECT_NE(m.find("evnts"), std::string::npos) << m;
}

TEST(JsRecord, LayoutIsTheKernels) {
  // time 0x01020304 ms, value -2 (0xfffe), type axis | INIT, number 7: little-endian fields.
  const auto r = encode_js_record(0x01020304u, -2, 0x82, 7);
  const std::array<uint8_t, 8> expected{0x04, 0x03, 0x02, 0x01, 0xfe, 0xff, 0x82, 0x07};
  EXPECT_EQ(r, expected);
  const auto e = pf::joystick::decode_js_event(r.data());
  ASSERT_TRUE(e);
  EXPECT_EQ(e->time_ms, 0x01020304u);
  EXPECT_EQ(e->value, -2);
  EXPECT_TRUE(e->is_axis());
  EXPECT_TRUE(e->is_init());
  EXPECT_EQ(e->number, 7);
}

}  // namespace
}  // namespace pf::joystick_emulate
