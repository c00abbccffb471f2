// Golden sizes and offsets of the px4_msgs layouts (release/1.14 and /1.15), computed by hand
// from the .msg files, against the emulator's encoder.
#include <gtest/gtest.h>

#include <cstring>

#include "px4_emulator/px4_codec.hpp"

using namespace pf::px4emu;

namespace {

template <class T>
T at(const std::vector<std::uint8_t>& b, std::size_t offset) {
  T v;
  std::memcpy(&v, b.data() + offset, sizeof(T));  // the test host is little-endian, as the wire
  return v;
}

}  // namespace

TEST(Px4Codec, BodySizesPerRelease) {
  EXPECT_EQ(body_size<OffboardControlMode>(Release::V1_15), 15u);
  EXPECT_EQ(body_size<OffboardControlMode>(Release::V1_14), 14u);
  EXPECT_EQ(body_size<BodySetpoint>(Release::V1_15), 28u);
  EXPECT_EQ(body_size<BodySetpoint>(Release::V1_14), 28u);
  EXPECT_EQ(body_size<VehicleCommand>(Release::V1_15), 56u);
  EXPECT_EQ(body_size<VehicleCommand>(Release::V1_14), 54u);
  EXPECT_EQ(body_size<VehicleCommandAck>(Release::V1_15), 25u);
  EXPECT_EQ(body_size<VehicleCommandAck>(Release::V1_14), 23u);
  EXPECT_EQ(body_size<VehicleStatus>(Release::V1_15), 82u);
  EXPECT_EQ(body_size<VehicleStatus>(Release::V1_14), 71u);
  EXPECT_EQ(body_size<VehicleOdometry>(Release::V1_15), 114u);
  EXPECT_EQ(body_size<VehicleOdometry>(Release::V1_14), 114u);
  EXPECT_EQ(body_size<VehicleAttitude>(Release::V1_15), 49u);
  EXPECT_EQ(body_size<VehicleAttitude>(Release::V1_14), 49u);
}

TEST(Px4Codec, VehicleOdometryOffsets) {
  VehicleOdometry m;
  m.timestamp = 0x0102030405060708ull;
  m.timestamp_sample = 42;
  m.pose_frame = 1;
  m.position = {1.5f, -2.5f, 3.5f};
  m.q = {0.5f, 0.25f, -0.125f, 0.75f};
  m.velocity_frame = 3;
  m.velocity = {4, 5, 6};
  m.angular_velocity = {7, 8, 9};
  m.position_variance = {10, 11, 12};
  m.orientation_variance = {13, 14, 15};
  m.velocity_variance = {16, 17, 18};
  m.reset_counter = 9;
  m.quality = -3;
  const auto b = encode(m, Release::V1_15);
  ASSERT_EQ(b.size(), 114u);
  EXPECT_EQ(b[0], 0x08);  // little-endian
  EXPECT_EQ(b[7], 0x01);
  EXPECT_EQ(at<std::uint64_t>(b, 0), m.timestamp);
  EXPECT_EQ(at<std::uint64_t>(b, 8), 42u);
  EXPECT_EQ(b[16], 1);
  EXPECT_EQ(b[17], 0);  // padding up to the float at 20
  EXPECT_FLOAT_EQ(at<float>(b, 20), 1.5f);
  EXPECT_FLOAT_EQ(at<float>(b, 28), 3.5f);
  EXPECT_FLOAT_EQ(at<float>(b, 32), 0.5f);   // q w
  EXPECT_FLOAT_EQ(at<float>(b, 44), 0.75f);  // q z
  EXPECT_EQ(b[48], 3);
  EXPECT_FLOAT_EQ(at<float>(b, 52), 4.0f);
  EXPECT_FLOAT_EQ(at<float>(b, 64), 7.0f);
  EXPECT_FLOAT_EQ(at<float>(b, 76), 10.0f);
  EXPECT_FLOAT_EQ(at<float>(b, 88), 13.0f);
  EXPECT_FLOAT_EQ(at<float>(b, 100), 16.0f);
  EXPECT_EQ(b[112], 9);
  EXPECT_EQ(static_cast<std::int8_t>(b[113]), -3);

  VehicleOdometry back;
  decode(b, Release::V1_15, back);
  EXPECT_EQ(back.timestamp, m.timestamp);
  EXPECT_EQ(back.q, m.q);
  EXPECT_EQ(back.velocity_variance, m.velocity_variance);
  EXPECT_EQ(back.quality, -3);
}

TEST(Px4Codec, VehicleCommandOffsetsBothReleases) {
  VehicleCommand c;
  c.timestamp = 7;
  c.param1 = 1;
  c.param2 = 6;
  c.param4 = -4;
  c.param5 = 5.25;
  c.param6 = -6.5;
  c.param7 = 7.75f;
  c.command = 176;
  c.target_system = 1;
  c.target_component = 2;
  c.source_system = 3;
  c.source_component = 0x0104;
  c.confirmation = 5;
  c.from_external = true;
  const auto b = encode(c, Release::V1_15);
  ASSERT_EQ(b.size(), 56u);
  EXPECT_FLOAT_EQ(at<float>(b, 8), 1.0f);
  EXPECT_FLOAT_EQ(at<float>(b, 12), 6.0f);
  EXPECT_FLOAT_EQ(at<float>(b, 20), -4.0f);
  EXPECT_DOUBLE_EQ(at<double>(b, 24), 5.25);
  EXPECT_DOUBLE_EQ(at<double>(b, 32), -6.5);
  EXPECT_FLOAT_EQ(at<float>(b, 40), 7.75f);
  EXPECT_EQ(at<std::uint32_t>(b, 44), 176u);
  EXPECT_EQ(b[48], 1);
  EXPECT_EQ(b[49], 2);
  EXPECT_EQ(b[50], 3);
  EXPECT_EQ(at<std::uint16_t>(b, 52), 0x0104);
  EXPECT_EQ(b[54], 5);
  EXPECT_EQ(b[55], 1);

  c.source_component = 4;
  const auto o = encode(c, Release::V1_14);
  ASSERT_EQ(o.size(), 54u);
  EXPECT_EQ(o[50], 3);
  EXPECT_EQ(o[51], 4);  // uint8 source_component, no padding
  EXPECT_EQ(o[52], 5);
  EXPECT_EQ(o[53], 1);
  VehicleCommand back;
  decode(o, Release::V1_14, back);
  EXPECT_EQ(back.source_component, 4);
  EXPECT_EQ(back.command, 176u);
  EXPECT_TRUE(back.from_external);
}

TEST(Px4Codec, VehicleStatusArmingAndNavStateOffsets) {
  for (Release r : {Release::V1_15, Release::V1_14}) {
    VehicleStatus s;
    s.timestamp = 1;
    s.armed_time = 2;
    s.takeoff_time = 3;
    s.arming_state = 2;
    s.latest_disarming_reason = 7;
    s.nav_state_timestamp = 99;
    s.nav_state_user_intention = 14;
    s.nav_state = 18;
    s.failsafe = true;
    s.system_id = 1;
    s.pre_flight_checks_pass = true;
    const auto b = encode(s, r);
    EXPECT_EQ(b[24], 2) << to_string(r);
    EXPECT_EQ(b[26], 7);
    EXPECT_EQ(at<std::uint64_t>(b, 32), 99u);
    EXPECT_EQ(b[40], 14);
    EXPECT_EQ(b[41], 18);
    EXPECT_EQ(b.back(), 1) << "pre_flight_checks_pass is the last byte";
    // failsafe: 1.15 after executor_in_charge@42, masks@44,48, failure_detector@52, hil@54, type@55
    EXPECT_EQ(b[r == Release::V1_15 ? 56 : 46], 1);
    EXPECT_EQ(b[r == Release::V1_15 ? 67 : 56], 1) << "system_id";
    VehicleStatus back;
    decode(b, r, back);
    EXPECT_EQ(back.nav_state, 18);
    EXPECT_TRUE(back.failsafe);
    EXPECT_TRUE(back.pre_flight_checks_pass);
  }
}

TEST(Px4Codec, AckOffsets) {
  VehicleCommandAck a;
  a.timestamp = 5;
  a.command = 400;
  a.result = 2;
  a.result_param1 = 3;
  a.result_param2 = -7;
  a.target_system = 9;
  a.target_component = 0x0201;
  a.from_external = true;
  const auto b = encode(a, Release::V1_15);
  ASSERT_EQ(b.size(), 25u);
  EXPECT_EQ(at<std::uint32_t>(b, 8), 400u);
  EXPECT_EQ(b[12], 2);
  EXPECT_EQ(b[13], 3);
  EXPECT_EQ(at<std::int32_t>(b, 16), -7);
  EXPECT_EQ(b[20], 9);
  EXPECT_EQ(at<std::uint16_t>(b, 22), 0x0201);
  EXPECT_EQ(b[24], 1);
  a.target_component = 1;
  const auto o = encode(a, Release::V1_14);
  ASSERT_EQ(o.size(), 23u);
  EXPECT_EQ(o[21], 1);
  EXPECT_EQ(o[22], 1);
}

TEST(Px4Codec, OffboardControlModeAndSetpoints) {
  OffboardControlMode m;
  m.timestamp = 3;
  m.thrust_and_torque = true;
  auto b = encode(m, Release::V1_15);
  ASSERT_EQ(b.size(), 15u);
  EXPECT_EQ(b[13], 1);  // thrust_and_torque after 5 flags at 8..12
  EXPECT_EQ(b[14], 0);
  OffboardControlMode o;
  o.actuator = true;
  b = encode(o, Release::V1_14);
  ASSERT_EQ(b.size(), 14u);
  EXPECT_EQ(b[13], 1);
  OffboardControlMode back;
  decode(b, Release::V1_14, back);
  EXPECT_TRUE(back.actuator);
  EXPECT_TRUE(back.any());

  BodySetpoint t;
  t.timestamp = 1;
  t.timestamp_sample = 2;
  t.xyz = {0.f, 0.f, -0.42f};
  b = encode(t, Release::V1_15);
  ASSERT_EQ(b.size(), 28u);
  EXPECT_FLOAT_EQ(at<float>(b, 24), -0.42f);
}

TEST(Px4Codec, AttitudeOffsets) {
  VehicleAttitude a;
  a.q = {1, 0, 0, 0};
  a.delta_q_reset = {0, 0, 0, 0.5f};
  a.quat_reset_counter = 4;
  const auto b = encode(a, Release::V1_15);
  ASSERT_EQ(b.size(), 49u);
  EXPECT_FLOAT_EQ(at<float>(b, 16), 1.0f);
  EXPECT_FLOAT_EQ(at<float>(b, 44), 0.5f);
  EXPECT_EQ(b[48], 4);
}

TEST(Px4Codec, SampleCheckAcceptsRtpsPaddingOnly) {
  const std::vector<std::uint8_t> body(82, 0xAB);
  auto sample = to_sample(body);
  ASSERT_EQ(sample.size(), 86u);
  EXPECT_EQ(sample[0], 0x00);
  EXPECT_EQ(sample[1], 0x01);
  std::span<const std::uint8_t> out;
  EXPECT_EQ(check_sample(sample, 82, &out), SampleCheck::Ok);
  EXPECT_EQ(out.size(), 82u);
  sample.push_back(0);
  sample.push_back(0);  // received 88 B: padded to a multiple of 4
  EXPECT_EQ(check_sample(sample, 82, &out), SampleCheck::Ok);
  EXPECT_EQ(out.size(), 82u);
  sample.push_back(0);  // 83..84 is beyond roundup4(82) = 84 -> no: 85 bytes of body
  sample.push_back(0);
  sample.push_back(0);
  EXPECT_EQ(check_sample(sample, 82, &out), SampleCheck::SizeMismatch);
  // A v1.14 status (71 B) against the v1.15 layout, even padded to 72.
  auto old = to_sample(std::vector<std::uint8_t>(72, 0));
  EXPECT_EQ(check_sample(old, 82, &out), SampleCheck::SizeMismatch);
  old[1] = 0x00;  // big-endian CDR
  EXPECT_EQ(check_sample(old, 72, &out), SampleCheck::BadEncapsulation);
  EXPECT_EQ(check_sample(std::vector<std::uint8_t>{0, 1}, 0, &out), SampleCheck::TooShort);
}

TEST(Px4Codec, Names) {
  EXPECT_EQ(type_name("VehicleStatus"), "px4_msgs::msg::dds_::VehicleStatus_");
  EXPECT_EQ(topic_name("", "out", "vehicle_status"), "rt/fmu/out/vehicle_status");
  EXPECT_EQ(topic_name("uav_1", "in", "vehicle_command"), "rt/uav_1/fmu/in/vehicle_command");
  EXPECT_EQ(topic_name("/uav_1/", "in", "vehicle_command"), "rt/uav_1/fmu/in/vehicle_command");
  EXPECT_EQ(parse_release("v1.14"), Release::V1_14);
  EXPECT_FALSE(parse_release("1.15").has_value());
}
