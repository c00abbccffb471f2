// The QoS contract lives in common/dds/profiles.xml; these checks keep edits to it honest.

#include "dds/profiles.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <map>
#include <memory>
#include <vector>

#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "dds_test_support.hpp"

namespace pf::dds::test {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

struct ExpectedQos {
  bool reliable;
  bool transient_local;
  int depth;
};

const std::map<std::string, ExpectedQos> kExpected{
    {kMocapPose, {true, true, 4096}},     {kImu, {true, true, 4096}},
    {kCommand, {true, true, 4096}},       {kControllerStatus, {true, true, 4096}},
    {kSimTruth, {true, true, 4096}},      {kSetpoint, {true, true, 16}},
    {kJoystickRaw, {false, false, 1}},    {kHealth, {true, true, 1}},
    {kLockstepClock, {true, true, 1024}}, {kLockstepAck, {true, true, 1024}},
    {kVehicleControl, {true, false, 16}}, {kVehicleStatus, {true, true, 4096}},
    {kLockstepTruth, {true, true, 4096}},
};

void check_participant_profile(const char* profile, bool expect_shm) {
  SCOPED_TRACE(profile);
  ensure_profiles_loaded();
  fdds::DomainParticipantQos qos;
  ASSERT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(profile, qos),
            ReturnCode_t::RETCODE_OK);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  bool udp = false;
  bool shm = false;
  for (const auto& transport : qos.transport().user_transports) {
    if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(transport)) {
      udp = true;
      EXPECT_EQ(u->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
      EXPECT_GE(u->maxInitialPeersRange, 32u);
    } else if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(transport)) {
      shm = true;
    } else {
      ADD_FAILURE() << "unexpected transport kind";
    }
  }
  EXPECT_TRUE(udp);
  EXPECT_EQ(shm, expect_shm);
  const auto& wire = qos.wire_protocol();
  EXPECT_TRUE(wire.builtin.metatrafficMulticastLocatorList.empty());
  EXPECT_TRUE(wire.default_multicast_locator_list.empty());
  EXPECT_EQ(wire.builtin.discovery_config.discoveryProtocol,
            eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE);
  EXPECT_EQ(wire.builtin.initialPeersList.size(), 1u);
  EXPECT_LE(wire.builtin.discovery_config.leaseDuration_announcementperiod.to_ns(), 500'000'000);
}

TEST(Profiles, ParticipantProfilesStayOnLoopback) {
  check_participant_profile(kDefaultParticipantProfile, true);
  check_participant_profile(kUdpParticipantProfile, false);
}

TEST_F(DdsTest, EveryTopicHasItsWriterAndReaderProfile) {
  Participant participant(claim_domain(113), "pf-test-profiles");
  auto* publisher = participant.native()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  auto* subscriber = participant.native()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  ASSERT_NE(publisher, nullptr);
  ASSERT_NE(subscriber, nullptr);
  // Every recorded topic, and the lockstep copy of the truth that is not recorded.
  std::vector<const char*> topics(std::begin(kAllTopics), std::end(kAllTopics));
  topics.push_back(kLockstepTruth);
  EXPECT_EQ(topics.size(), kExpected.size());

  for (const char* topic : topics) {
    SCOPED_TRACE(topic);
    const auto& expected = kExpected.at(topic);
    fdds::DataWriterQos w;
    fdds::DataReaderQos r;
    ASSERT_EQ(publisher->get_datawriter_qos_from_profile(topic, w), ReturnCode_t::RETCODE_OK);
    ASSERT_EQ(subscriber->get_datareader_qos_from_profile(topic, r), ReturnCode_t::RETCODE_OK);

    const auto reliability =
        expected.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    const auto durability =
        expected.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    EXPECT_EQ(w.reliability().kind, reliability);
    EXPECT_EQ(r.reliability().kind, reliability);
    EXPECT_EQ(w.durability().kind, durability);
    EXPECT_EQ(r.durability().kind, durability);
    EXPECT_EQ(w.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
    EXPECT_EQ(r.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
    EXPECT_EQ(w.history().depth, expected.depth);
    EXPECT_EQ(r.history().depth, expected.depth);
    EXPECT_EQ(w.data_sharing().kind(), fdds::OFF);
    EXPECT_EQ(r.data_sharing().kind(), fdds::OFF);
    EXPECT_EQ(w.publish_mode().kind, fdds::SYNCHRONOUS_PUBLISH_MODE);
    if (expected.reliable) {
      // Not Fast DDS's 0, which wakes the writer's event thread for every sample (profiles.xml).
      const auto& suppression = w.reliable_writer_qos().times.nackSupressionDuration;
      EXPECT_EQ(suppression.seconds, 0);
      EXPECT_EQ(suppression.nanosec, 5'000'000u);
    }
  }
  participant.native()->delete_publisher(publisher);
  participant.native()->delete_subscriber(subscriber);
}

}  // namespace
}  // namespace pf::dds::test
