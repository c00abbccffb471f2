// Golden bytes: every message pf-px4-bridge exchanges with PX4, serialised by the generated code
// of idl/px4/v1_15, equals the layout worked out by hand from px4_msgs release/1.15 (each field at
// its own alignment from the start of the body, no trailing pad, XCDR1 little-endian header
// 00 01 00 00). And the decoder refuses what is not that layout instead of misreading it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "px4/release.hpp"
#include "px4_bridge/px4_wire.hpp"
#include "px4_msgsPubSubTypes.h"

namespace pf::px4 {
namespace {

namespace msgs = px4_msgs::msg::dds_;

// A body of `size` zero bytes with values placed at hand-computed offsets.
struct Golden {
  explicit Golden(size_t size) : body(size, 0) {}
  template <class T>
  Golden& at(size_t offset, T value) {
    EXPECT_LE(offset + sizeof(T), body.size()) << "offset " << offset;
    EXPECT_EQ(offset % sizeof(T), 0u) << "misaligned golden offset " << offset;
    std::memcpy(body.data() + offset, &value, sizeof(T));  // x86-64: little-endian, as XCDR1 LE
    return *this;
  }
  std::vector<uint8_t> wire() const {
    std::vector<uint8_t> out(4 + body.size(), 0);
    out[1] = 0x01;
    std::copy(body.begin(), body.end(), out.begin() + 4);
    return out;
  }
  std::vector<uint8_t> body;
};

const Release& v115() { return find_release("v1.15"); }

TEST(Px4Wire, OffboardControlMode) {
  msgs::OffboardControlMode_ m;
  m.timestamp(0x0102030405060708ull);
  m.thrust_and_torque(true);
  m.body_rate(false);
  const auto golden = Golden(15).at<uint64_t>(0, 0x0102030405060708ull).at<uint8_t>(13, 1);
  EXPECT_EQ(encode<msgs::OffboardControlMode_PubSubType>(m), golden.wire());
  EXPECT_EQ(golden.body.size(), v115().body_bytes.at("OffboardControlMode"));
}

TEST(Px4Wire, ThrustAndTorqueSetpoints) {
  msgs::VehicleThrustSetpoint_ t;
  t.timestamp(11);
  t.timestamp_sample(22);
  t.xyz({0.0f, 0.0f, -0.42f});
  EXPECT_EQ(encode<msgs::VehicleThrustSetpoint_PubSubType>(t),
            Golden(28).at<uint64_t>(0, 11).at<uint64_t>(8, 22).at<float>(24, -0.42f).wire());
  msgs::VehicleTorqueSetpoint_ q;
  q.timestamp(33);
  q.timestamp_sample(44);
  q.xyz({0.1f, -0.2f, 0.3f});
  EXPECT_EQ(encode<msgs::VehicleTorqueSetpoint_PubSubType>(q), Golden(28)
                                                                   .at<uint64_t>(0, 33)
                                                                   .at<uint64_t>(8, 44)
                                                                   .at<float>(16, 0.1f)
                                                                   .at<float>(20, -0.2f)
                                                                   .at<float>(24, 0.3f)
                                                                   .wire());
  EXPECT_EQ(28u, v115().body_bytes.at("VehicleThrustSetpoint"));
}

TEST(Px4Wire, VehicleCommand) {
  msgs::VehicleCommand_ c;
  c.timestamp(1234567);
  c.param1(1.0f);
  c.param2(6.0f);
  c.param3(3.5f);
  c.param4(-4.5f);
  c.param5(55.25);
  c.param6(-66.5);
  c.param7(7.75f);
  c.command(176);
  c.target_system(1);
  c.target_component(2);
  c.source_system(3);
  c.source_component(0x1234);
  c.confirmation(5);
  c.from_external(true);
  const auto golden = Golden(56)
                          .at<uint64_t>(0, 1234567)
                          .at<float>(8, 1.0f)
                          .at<float>(12, 6.0f)
                          .at<float>(16, 3.5f)
                          .at<float>(20, -4.5f)
                          .at<double>(24, 55.25)
                          .at<double>(32, -66.5)
                          .at<float>(40, 7.75f)
                          .at<uint32_t>(44, 176)
                          .at<uint8_t>(48, 1)
                          .at<uint8_t>(49, 2)
                          .at<uint8_t>(50, 3)
                          .at<uint16_t>(52, 0x1234)
                          .at<uint8_t>(54, 5)
                          .at<uint8_t>(55, 1);
  EXPECT_EQ(encode<msgs::VehicleCommand_PubSubType>(c), golden.wire());
  EXPECT_EQ(56u, v115().body_bytes.at("VehicleCommand"));
}

TEST(Px4Wire, VehicleCommandAck) {
  msgs::VehicleCommandAck_ a;
  a.timestamp(99);
  a.command(400);
  a.result(2);
  a.result_param1(7);
  a.result_param2(-8);
  a.target_system(1);
  a.target_component(0x0203);
  a.from_external(true);
  const auto golden = Golden(25)
                          .at<uint64_t>(0, 99)
                          .at<uint32_t>(8, 400)
                          .at<uint8_t>(12, 2)
                          .at<uint8_t>(13, 7)
                          .at<int32_t>(16, -8)
                          .at<uint8_t>(20, 1)
                          .at<uint16_t>(22, 0x0203)
                          .at<uint8_t>(24, 1);
  EXPECT_EQ(encode<msgs::VehicleCommandAck_PubSubType>(a), golden.wire());
  EXPECT_EQ(25u, v115().body_bytes.at("VehicleCommandAck"));
}

TEST(Px4Wire, VehicleStatus) {
  msgs::VehicleStatus_ s;
  s.timestamp(1);
  s.armed_time(2);
  s.takeoff_time(3);
  s.arming_state(2);
  s.latest_disarming_reason(9);
  s.nav_state_timestamp(4);
  s.nav_state_user_intention(14);
  s.nav_state(18);
  s.valid_nav_states_mask(0xA0B0C0D0u);
  s.can_set_nav_states_mask(0x01020304u);
  s.failure_detector_status(0x0506);
  s.failsafe(true);
  s.system_id(1);
  s.pre_flight_checks_pass(true);
  const auto golden = Golden(82)
                          .at<uint64_t>(0, 1)
                          .at<uint64_t>(8, 2)
                          .at<uint64_t>(16, 3)
                          .at<uint8_t>(24, 2)   // arming_state
                          .at<uint8_t>(26, 9)   // latest_disarming_reason
                          .at<uint64_t>(32, 4)  // nav_state_timestamp (27 -> 32)
                          .at<uint8_t>(40, 14)  // nav_state_user_intention
                          .at<uint8_t>(41, 18)  // nav_state
                          .at<uint32_t>(44, 0xA0B0C0D0u)
                          .at<uint32_t>(48, 0x01020304u)
                          .at<uint16_t>(52, 0x0506)
                          .at<uint8_t>(56, 1)   // failsafe
                          .at<uint8_t>(67, 1)   // system_id
                          .at<uint8_t>(81, 1);  // pre_flight_checks_pass, the last byte
  EXPECT_EQ(encode<msgs::VehicleStatus_PubSubType>(s), golden.wire());
  EXPECT_EQ(82u, v115().body_bytes.at("VehicleStatus"));
}

msgs::VehicleOdometry_ sample_odometry() {
  msgs::VehicleOdometry_ o;
  o.timestamp(10);
  o.timestamp_sample(20);
  o.pose_frame(1);
  o.position({1.0f, 2.0f, -3.0f});
  o.q({0.5f, 0.5f, -0.5f, 0.5f});
  o.velocity_frame(1);
  o.velocity({0.25f, 0.5f, 0.75f});
  o.angular_velocity({0.01f, 0.02f, 0.03f});
  o.position_variance({1e-4f, 2e-4f, 3e-4f});
  o.orientation_variance({4e-4f, 5e-4f, 6e-4f});
  o.velocity_variance({7e-4f, 8e-4f, 9e-4f});
  o.reset_counter(3);
  o.quality(-1);
  return o;
}

TEST(Px4Wire, VehicleOdometry) {
  Golden g(114);
  g.at<uint64_t>(0, 10).at<uint64_t>(8, 20).at<uint8_t>(16, 1);
  const float position[] = {1.0f, 2.0f, -3.0f}, q[] = {0.5f, 0.5f, -0.5f, 0.5f},
              velocity[] = {0.25f, 0.5f, 0.75f}, omega[] = {0.01f, 0.02f, 0.03f},
              pv[] = {1e-4f, 2e-4f, 3e-4f}, ov[] = {4e-4f, 5e-4f, 6e-4f}, vv[] = {7e-4f, 8e-4f, 9e-4f};
  for (int i = 0; i < 3; ++i) g.at<float>(20 + 4 * i, position[i]);
  for (int i = 0; i < 4; ++i) g.at<float>(32 + 4 * i, q[i]);
  g.at<uint8_t>(48, 1);
  for (int i = 0; i < 3; ++i) {
    g.at<float>(52 + 4 * i, velocity[i]).at<float>(64 + 4 * i, omega[i]).at<float>(76 + 4 * i, pv[i]);
    g.at<float>(88 + 4 * i, ov[i]).at<float>(100 + 4 * i, vv[i]);
  }
  g.at<uint8_t>(112, 3).at<int8_t>(113, -1);
  EXPECT_EQ(encode<msgs::VehicleOdometry_PubSubType>(sample_odometry()), g.wire());
  EXPECT_EQ(114u, v115().body_bytes.at("VehicleOdometry"));
}

TEST(Px4Wire, VehicleAttitudeAndAngularVelocity) {
  msgs::VehicleAttitude_ a;
  a.timestamp(5);
  a.timestamp_sample(6);
  a.q({1.0f, 0.0f, 0.0f, 0.0f});
  a.delta_q_reset({0.0f, 0.0f, 0.0f, 1.0f});
  a.quat_reset_counter(2);
  EXPECT_EQ(encode<msgs::VehicleAttitude_PubSubType>(a), Golden(49)
                                                             .at<uint64_t>(0, 5)
                                                             .at<uint64_t>(8, 6)
                                                             .at<float>(16, 1.0f)
                                                             .at<float>(44, 1.0f)
                                                             .at<uint8_t>(48, 2)
                                                             .wire());
  msgs::VehicleAngularVelocity_ w;
  w.timestamp(7);
  w.timestamp_sample(8);
  w.xyz({0.1f, 0.2f, 0.3f});
  w.xyz_derivative({1.0f, 2.0f, 3.0f});
  EXPECT_EQ(encode<msgs::VehicleAngularVelocity_PubSubType>(w), Golden(40)
                                                                    .at<uint64_t>(0, 7)
                                                                    .at<uint64_t>(8, 8)
                                                                    .at<float>(16, 0.1f)
                                                                    .at<float>(20, 0.2f)
                                                                    .at<float>(24, 0.3f)
                                                                    .at<float>(28, 1.0f)
                                                                    .at<float>(32, 2.0f)
                                                                    .at<float>(36, 3.0f)
                                                                    .wire());
  EXPECT_EQ(49u, v115().body_bytes.at("VehicleAttitude"));
  EXPECT_EQ(40u, v115().body_bytes.at("VehicleAngularVelocity"));
}

dds::OpaqueSample opaque(std::vector<uint8_t> bytes) { return dds::OpaqueSample{std::move(bytes)}; }

TEST(Px4Wire, DecodesTheLayoutAndItsRtpsPadding) {
  const auto bytes = encode<msgs::VehicleOdometry_PubSubType>(sample_odometry());
  DecodeError e;
  auto o = decode<msgs::VehicleOdometry_PubSubType>(opaque(bytes), 114, "v1.15", &e);
  ASSERT_TRUE(o) << e.what;
  EXPECT_EQ(o->timestamp_sample(), 20u);
  EXPECT_EQ(o->quality(), -1);
  auto padded = bytes;
  padded.resize(bytes.size() + 2, 0);  // a reader's payload is padded to a multiple of 4
  EXPECT_TRUE((decode<msgs::VehicleOdometry_PubSubType>(opaque(padded), 114, "v1.15", &e)));
}

TEST(Px4Wire, RefusesAnotherReleasesSizeNamingBoth) {
  // A v1.14 VehicleStatus is 71 bytes; read as the 82-byte v1.15 layout it would be garbage.
  std::vector<uint8_t> v114 = {0x00, 0x01, 0x00, 0x00};
  v114.resize(4 + 71, 0);
  DecodeError e;
  EXPECT_FALSE((decode<msgs::VehicleStatus_PubSubType>(opaque(v114), 82, "v1.15", &e)));
  EXPECT_EQ(e.what, "71-byte body, the v1.15 layout has 82");
  // Longer than the layout and its padding: refused too, not read by its prefix.
  auto longer = encode<msgs::VehicleStatus_PubSubType>(msgs::VehicleStatus_());
  longer.resize(longer.size() + 8, 0);
  EXPECT_FALSE((decode<msgs::VehicleStatus_PubSubType>(opaque(longer), 82, "v1.15", &e)));
}

TEST(Px4Wire, RefusesBigEndianAndBadBooleansWithoutThrowing) {
  auto bytes = encode<msgs::VehicleStatus_PubSubType>(msgs::VehicleStatus_());
  DecodeError e;
  auto big = bytes;
  big[1] = 0x00;  // CDR big-endian
  EXPECT_FALSE((decode<msgs::VehicleStatus_PubSubType>(opaque(big), 82, "v1.15", &e)));
  EXPECT_NE(e.what.find("not XCDR1 little-endian"), std::string::npos);
  auto bad_bool = bytes;
  bad_bool[4 + 56] = 7;  // failsafe is a bool: Fast CDR throws on anything but 0 and 1
  EXPECT_NO_THROW({
    const auto r = decode<msgs::VehicleStatus_PubSubType>(opaque(bad_bool), 82, "v1.15", &e);
    EXPECT_FALSE(r);
  });
  EXPECT_FALSE((decode<msgs::VehicleStatus_PubSubType>(opaque({0x00, 0x01}), 82, "v1.15", &e)));
}

TEST(Px4Release, TableGivesWireNamesPerLine) {
  const Release& r = v115();
  EXPECT_EQ(wire_topic(r, "", Direction::In, "vehicle_thrust_setpoint"), "rt/fmu/in/vehicle_thrust_setpoint");
  EXPECT_EQ(wire_topic(r, "uav_1", Direction::Out, "vehicle_status"), "rt/uav_1/fmu/out/vehicle_status");
  EXPECT_EQ(wire_topic(find_release("v1.16"), "", Direction::Out, "vehicle_status"),
            "rt/fmu/out/vehicle_status_v1");
  EXPECT_EQ(wire_type("VehicleStatus"), "px4_msgs::msg::dds_::VehicleStatus_");
  EXPECT_EQ(find_release("v1.14").body_bytes.at("VehicleStatus"), 71u);
  EXPECT_THROW(find_release("v2.0"), std::invalid_argument);
  EXPECT_TRUE(body_size_fits(84, 82));
  EXPECT_FALSE(body_size_fits(85, 82));
  EXPECT_FALSE(body_size_fits(80, 82));
  // The type names the generated code registers are PX4's.
  EXPECT_EQ(msgs::VehicleStatus_PubSubType().getName(), wire_type("VehicleStatus"));
  EXPECT_EQ(msgs::VehicleOdometry_PubSubType().getName(), wire_type("VehicleOdometry"));
}

}  // namespace
}  // namespace pf::px4
