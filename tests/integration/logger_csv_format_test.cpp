#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "dds/topics.hpp"
#include "logger/csv_format.hpp"
#include "logger/recorder.hpp"
#include "logger/topic_codec.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::logger {
namespace {

std::string join(const std::vector<std::string>& columns) {
  std::string line;
  for (const auto& c : columns) line += (line.empty() ? "" : ",") + c;
  return line;
}

TEST(CsvFormat, HeadersFollowIdlOrderAndAxisNaming) {
  EXPECT_EQ(join(csv_columns<pf::msg::SimTruth>()),
            "vehicle_id,stamp_ns,step,position_x,position_y,position_z,velocity_x,velocity_y,velocity_z,"
            "orientation_w,orientation_x,orientation_y,orientation_z,omega_body_x,omega_body_y,omega_body_z,"
            "thrust,torque_body_x,torque_body_y,torque_body_z");
  EXPECT_EQ(join(csv_columns<pf::msg::MocapPose>()),
            "vehicle_id,stamp_ns,frame_number,tracking_valid,position_x,position_y,position_z,"
            "orientation_w,orientation_x,orientation_y,orientation_z,velocity_x,velocity_y,velocity_z");
  EXPECT_EQ(
      join(csv_columns<pf::msg::Setpoint>()),
      "vehicle_id,source,stamp_ns,seq,position_x,position_y,position_z,velocity_x,velocity_y,velocity_z,yaw,"
      "priority,released");
  EXPECT_EQ(join(csv_columns<pf::msg::ActuatorCommand>()),
            "vehicle_id,stamp_ns,state_stamp_ns,seq,thrust,torque_body_x,torque_body_y,torque_body_z,"
            "controller_mode,inputs_fresh");
  EXPECT_EQ(
      join(csv_columns<pf::msg::ControllerStatus>()),
      "vehicle_id,stamp_ns,mode,force_world_x,force_world_y,force_world_z,q_desired_w,q_desired_x,"
      "q_desired_y,q_desired_z,omega_desired_x,omega_desired_y,omega_desired_z,thrust,"
      "position_error_x,position_error_y,position_error_z,velocity_error_x,velocity_error_y,"
      "velocity_error_z,attitude_error_x,attitude_error_y,attitude_error_z,setpoints_rejected,inputs_fresh,"
      "pose_late,mode_reason,"
      "setpoint_source,reference_position_x,reference_position_y,reference_position_z,reference_velocity_x,"
      "reference_velocity_y,reference_velocity_z,reference_yaw");
  EXPECT_EQ(join(csv_columns<pf::msg::ImuState>()),
            "vehicle_id,stamp_ns,seq,orientation_w,orientation_x,orientation_y,orientation_z,"
            "omega_body_x,omega_body_y,omega_body_z,accel_body_x,accel_body_y,accel_body_z");
  EXPECT_EQ(join(csv_columns<pf::msg::JoystickRaw>()), "vehicle_id,stamp_ns,device,axes,buttons,connected");
  EXPECT_EQ(join(csv_columns<pf::msg::NodeHealth>()), "vehicle_id,node,stamp_ns,state,pid,detail");
  EXPECT_EQ(join(csv_columns<pf::msg::LockstepClock>()),
            "vehicle_id,step,stamp_ns,phase,imu_count,command_count,status_count,sensors,sensor_topics,"
            "published,asked,lookahead");
  EXPECT_EQ(join(csv_columns<pf::msg::LockstepAck>()),
            "vehicle_id,node,step,published_count,topic,next_publish_ns,volunteers,promised_frames,"
            "frame_period_ns");
}

TEST(CsvFormat, RowHasOneValuePerHeaderColumn) {
  pf::msg::ControllerStatus status;
  std::string row;
  append_csv_row(status, row);
  const auto commas = static_cast<std::size_t>(std::count(row.begin(), row.end(), ','));
  EXPECT_EQ(commas + 1, csv_columns<pf::msg::ControllerStatus>().size());
}

TEST(CsvFormat, ScalarsBooleansOctetsAndDoubles) {
  pf::msg::MocapPose pose;
  pose.vehicle_id(7);
  pose.stamp_ns(18446744073709551615ull);
  pose.frame_number(0);
  pose.tracking_valid(true);
  pose.position({0.1, -0.0, 1.0 / 3.0});
  pose.orientation(
      {1.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(), -2.5});
  pose.velocity({std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e22});
  std::string row;
  append_csv_row(pose, row);
  EXPECT_EQ(row,
            "7,18446744073709551615,0,1,0.10000000000000001,-0,0.33333333333333331,1,"
            "4.9406564584124654e-324,1.7976931348623157e+308,-2.5,nan,inf,1e+22");

  pf::msg::ControllerStatus status;
  status.mode(pf::msg::MODE_FAILSAFE);
  row.clear();
  append_csv_row(status, row);
  EXPECT_EQ(row.substr(0, 6), "0,0,2,");  // octet as a number, not a raw byte
}

TEST(CsvFormat, SequencesJoinWithSemicolonsAndStringsQuoteOnlyWhenNeeded) {
  pf::msg::JoystickRaw joystick;
  joystick.vehicle_id(1);
  joystick.stamp_ns(5);
  joystick.device("/dev/input/js0");
  joystick.axes({-32767, 0, 32767});
  joystick.buttons({true, false, true});
  std::string row;
  append_csv_row(joystick, row);
  EXPECT_EQ(row, "1,5,/dev/input/js0,-32767;0;32767,1;0;1,0");

  joystick.device("pad, \"left\"");
  joystick.axes({});
  joystick.buttons({});
  row.clear();
  append_csv_row(joystick, row);
  EXPECT_EQ(row, "1,5,\"pad, \"\"left\"\"\",,,0");
}

TEST(CsvFormat, DoublesRoundTripBitExact) {
  const double values[] = {0.1,
                           1.0 / 3.0,
                           -0.0,
                           5e-324,
                           2.2250738585072014e-308,
                           1.7976931348623157e308,
                           -123456.789e-7,
                           std::numbers::pi,
                           std::nextafter(1.0, 2.0)};
  for (double v : values) {
    std::string text;
    append_csv_double(text, v);
    const double back = std::strtod(text.c_str(), nullptr);
    EXPECT_EQ(std::memcmp(&back, &v, sizeof v), 0) << text;
  }
}

TEST(CsvFormat, DoublesAreSpelledExactlyAsPrintfG17) {
  // The contract is %.17g; the formatter is not printf, so compare over random bit patterns
  // (every exponent, subnormals, NaNs with sign and payload) and the edges.
  std::mt19937_64 rng(13);
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                -1.0,
                                1e16,
                                1e17,
                                1e-5,
                                1e-4,
                                123456789012345678.0,
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::quiet_NaN(),
                                -std::numeric_limits<double>::quiet_NaN(),
                                std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::max()};
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    values.push_back(v);
  }
  for (double v : values) {
    char expected[40];
    std::snprintf(expected, sizeof expected, "%.17g", v);
    std::string text;
    append_csv_double(text, v);
    ASSERT_EQ(text, expected);
  }
}

TEST(CsvFormat, FileNameReplacesSlashes) {
  EXPECT_EQ(csv_file_name("pf/sim/truth"), "pf_sim_truth.csv");
  EXPECT_EQ(csv_file_name("pf/setpoint"), "pf_setpoint.csv");
}

TEST(TopicSelection, RegexSelectsInContractOrderAndRejectsBadPatterns) {
  EXPECT_EQ(select_topics("").size(), std::size(dds::kAllTopics));
  EXPECT_EQ(select_topics("^pf/(sim|vehicle)/"),
            (std::vector<std::string>{"pf/vehicle/imu", "pf/vehicle/command", "pf/sim/truth",
                                      "pf/vehicle/control", "pf/vehicle/status"}));
  EXPECT_EQ(select_topics("lockstep"), (std::vector<std::string>{"pf/lockstep/clock", "pf/lockstep/ack"}));
  EXPECT_THROW(select_topics("(unclosed"), std::invalid_argument);
  EXPECT_THROW(select_topics("^nothing$"), std::invalid_argument);
}

TEST(TopicSelection, SplitTopicList) {
  EXPECT_EQ(split_topic_list(""), std::vector<std::string>{});
  EXPECT_EQ(split_topic_list("pf/sim/truth, pf/vehicle/imu,,"),
            (std::vector<std::string>{"pf/sim/truth", "pf/vehicle/imu"}));
}

TEST(TopicCodecTest, CdrBytesDeserializeToTheSameSample) {
  TypedCodec<pf::msg::SimTruthPubSubType> codec("pf/sim/truth");
  EXPECT_EQ(codec.type_name(), "pf::msg::SimTruth");
  pf::msg::SimTruth truth;
  truth.vehicle_id(3);
  truth.step(42);
  truth.position({1.5, -2.25, 1.0 / 3.0});
  const auto bytes = codec.serialize_cdr(&truth);
  ASSERT_GT(bytes.size(), 4u);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  pf::msg::SimTruth back;
  pf::msg::SimTruthPubSubType type;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  EXPECT_EQ(back, truth);
  EXPECT_EQ(codec.vehicle_id(&truth), 3u);
}

TEST(TopicCodecTest, AKeptBufferGetsTheBytesOfAFreshOne) {
  // The recorder hands the codec a buffer of an earlier, longer sample: nothing of it may stay.
  TypedCodec<pf::msg::ControllerStatusPubSubType> codec("pf/controller/status");
  pf::msg::ControllerStatus longer;
  longer.mode_reason(std::string(150, 'x'));
  longer.setpoint_source("mission");
  pf::msg::ControllerStatus shorter;
  shorter.vehicle_id(2);
  shorter.thrust(4.2);
  std::vector<std::uint8_t> kept;
  codec.serialize_cdr_into(&longer, kept);
  const std::size_t longer_size = kept.size();
  codec.serialize_cdr_into(&shorter, kept);
  EXPECT_LT(kept.size(), longer_size);
  EXPECT_EQ(kept, codec.serialize_cdr(&shorter));
  codec.serialize_cdr_into(&longer, kept);
  EXPECT_EQ(kept, codec.serialize_cdr(&longer));
}

}  // namespace
}  // namespace pf::logger
