// The realtime QoS family: what a vehicle expects (fresh data, no replay of old commands, a
// command deadline), and readers for the recorder that still match it.
#include <atomic>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <thread>

#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "dds_test_support.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::dds::test {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using namespace std::chrono_literals;

struct Expected {
  const char* topic;
  bool reliable;
  bool transient_local;
  int depth;
};

TEST_F(DdsTest, RealtimeProfilesAreWhatAVehicleExpects) {
  Participant participant(claim_domain(115), "pf-test-realtime-profiles");
  auto* publisher = participant.native()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  auto* subscriber = participant.native()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  const Expected realtime[] = {
      {kMocapPose, false, false, 1},        {kImu, false, false, 1},    {kSimTruth, false, false, 1},
      {kControllerStatus, false, false, 1}, {kCommand, true, false, 1}, {kSetpoint, true, true, 1},
      {kVehicleStatus, true, true, 1},
  };
  for (const auto& e : realtime) {
    SCOPED_TRACE(e.topic);
    fdds::DataWriterQos w;
    fdds::DataReaderQos r, rec;
    ASSERT_EQ(qos_profile_name(e.topic, QosSet::Realtime), std::string("realtime:") + e.topic);
    ASSERT_EQ(publisher->get_datawriter_qos_from_profile(qos_profile_name(e.topic, QosSet::Realtime), w),
              ReturnCode_t::RETCODE_OK);
    ASSERT_EQ(subscriber->get_datareader_qos_from_profile(qos_profile_name(e.topic, QosSet::Realtime), r),
              ReturnCode_t::RETCODE_OK);
    ASSERT_EQ(
        subscriber->get_datareader_qos_from_profile(qos_profile_name(e.topic, QosSet::RealtimeRecorder), rec),
        ReturnCode_t::RETCODE_OK);
    const auto reliability = e.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    const auto durability =
        e.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    EXPECT_EQ(w.reliability().kind, reliability);
    EXPECT_EQ(r.reliability().kind, reliability);
    EXPECT_EQ(rec.reliability().kind, reliability);
    EXPECT_EQ(w.durability().kind, durability);
    EXPECT_EQ(r.durability().kind, durability);
    EXPECT_EQ(w.history().depth, e.depth);
    EXPECT_EQ(r.history().depth, e.depth);
    EXPECT_EQ(rec.history().depth, 4096) << "the recorder keeps a deep history";
  }
  fdds::DataWriterQos command;
  publisher->get_datawriter_qos_from_profile("realtime:pf/vehicle/command", command);
  EXPECT_EQ(command.deadline().period.to_ns(), 10'000'000) << "5 command periods at 500 Hz";
  // Topics without a realtime profile keep their one profile.
  EXPECT_EQ(qos_profile_name(kHealth, QosSet::Realtime), kHealth);
  EXPECT_EQ(qos_profile_name(kVehicleControl, QosSet::RealtimeRecorder), kVehicleControl);
  EXPECT_EQ(qos_profile_name(kImu, QosSet::Lockstep), kImu);
  participant.native()->delete_publisher(publisher);
  participant.native()->delete_subscriber(subscriber);
}

TEST_F(DdsTest, RealtimeWritersMatchVehicleAndRecorderReaders) {
  Participant participant(claim_domain(117), "pf-test-realtime-match");
  auto imu = participant.make_writer<pf::msg::ImuStatePubSubType>(kImu, QosSet::Realtime);
  auto command = participant.make_writer<pf::msg::ActuatorCommandPubSubType>(kCommand, QosSet::Realtime);
  auto vehicle_imu = participant.make_reader<pf::msg::ImuStatePubSubType>(
      kImu, [](const auto&) {}, QosSet::Realtime);
  auto recorder_imu = participant.make_reader<pf::msg::ImuStatePubSubType>(
      kImu, [](const auto&) {}, QosSet::RealtimeRecorder);
  auto recorder_command = participant.make_reader<pf::msg::ActuatorCommandPubSubType>(
      kCommand, [](const auto&) {}, QosSet::RealtimeRecorder);
  // A lockstep (reliable) reader cannot match a best-effort writer: why the recorder has its own family.
  auto lockstep_imu = participant.make_reader<pf::msg::ImuStatePubSubType>(kImu, [](const auto&) {});
  EXPECT_TRUE(imu.wait_for_matched(2, kGuard));
  EXPECT_TRUE(vehicle_imu.wait_for_matched(1, kGuard));
  EXPECT_TRUE(recorder_imu.wait_for_matched(1, kGuard));
  EXPECT_TRUE(recorder_command.wait_for_matched(1, kGuard));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(imu.matched(), 2);
  EXPECT_EQ(lockstep_imu.matched(), 0);
}

TEST_F(DdsTest, LateJoiningVehicleGetsNoOldCommandAndMissedDeadlinesAreReported) {
  Participant controller(claim_domain(118), "pf-test-controller");
  Participant vehicle(118, "pf-test-vehicle");
  auto command = controller.make_writer<pf::msg::ActuatorCommandPubSubType>(kCommand, QosSet::Realtime);
  pf::msg::ActuatorCommand c;
  c.vehicle_id(1);
  for (uint64_t i = 0; i < 200; ++i) {
    c.seq(i);
    ASSERT_TRUE(command.write(c));
  }
  Inbox<pf::msg::ActuatorCommand> received;
  std::atomic<int> deadline_misses{0};
  auto reader = vehicle.make_reader<pf::msg::ActuatorCommandPubSubType>(
      kCommand, [&](const auto& m) { received.push(m); }, QosSet::Realtime, [&] { ++deadline_misses; });
  ASSERT_TRUE(reader.wait_for_matched(1, kGuard));
  ASSERT_TRUE(command.wait_for_matched(1, kGuard));
  std::this_thread::sleep_for(300ms);
  std::vector<pf::msg::ActuatorCommand> got;
  received.wait_for(0, got);  // what arrived so far, without waiting
  EXPECT_TRUE(got.empty()) << "a late joiner was handed " << got.size() << " old command(s), first seq "
                           << (got.empty() ? 0 : got.front().seq());
  // Fresh commands arrive; once they stop, the 10 ms deadline passes and is reported.
  for (uint64_t i = 200; i < 250; ++i) {
    c.seq(i);
    ASSERT_TRUE(command.write(c));
    std::this_thread::sleep_for(2ms);
  }
  // The first sample after matching may race the reliable handshake; what matters is that nothing
  // older than the join arrives and the stream then flows.
  ASSERT_TRUE(received.wait_for(40, got)) << got.size() << " of 50 fresh commands arrived";
  EXPECT_GE(got.front().seq(), 200u);
  const int misses_while_fresh = deadline_misses.load();
  const auto give_up = std::chrono::steady_clock::now() + kGuard;
  while (deadline_misses.load() == misses_while_fresh && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_GT(deadline_misses.load(), misses_while_fresh) << "no deadline miss after the commands stopped";
  vehicle.close();
}

}  // namespace
}  // namespace pf::dds::test
