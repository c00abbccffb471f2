#include <algorithm>

#include <unistd.h>

#include <gtest/gtest.h>

#include "dds/app.hpp"
#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "dds_test_support.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::dds::test {
namespace {

using pf::msg::MocapPose;
using pf::msg::MocapPosePubSubType;

MocapPose make_pose(std::uint32_t vehicle, std::uint64_t frame) {
    MocapPose pose;
    pose.vehicle_id(vehicle);
    pose.stamp_ns(1'000'000'000ull + frame);
    pose.frame_number(frame);
    pose.tracking_valid(true);
    pose.position({1.0, -2.0, 3.5});
    pose.orientation({1.0, 0.0, 0.0, 0.0});
    pose.velocity({0.1, 0.2, 0.3});
    return pose;
}

TEST_F(DdsTest, KeyedSampleCrossesParticipants) {
    const auto domain = claim_domain(102);
    Inbox<MocapPose> inbox;
    Participant sender(domain, "pf-test-sender");
    Participant receiver(domain, "pf-test-receiver");
    auto writer = sender.make_writer<MocapPosePubSubType>(kMocapPose);
    auto reader = receiver.make_reader<MocapPosePubSubType>(
        kMocapPose, [&](const MocapPose& pose) { inbox.push(pose); });

    ASSERT_TRUE(writer.wait_for_matched(1, kGuard));
    ASSERT_TRUE(reader.wait_for_matched(1, kGuard));
    EXPECT_EQ(writer.matched(), 1);
    ASSERT_TRUE(writer.write(make_pose(7, 42)));

    std::vector<MocapPose> got;
    ASSERT_TRUE(inbox.wait_for(1, got));
    EXPECT_EQ(got.front().vehicle_id(), 7u);
    EXPECT_EQ(got.front().frame_number(), 42u);
    EXPECT_EQ(got.front().position()[2], 3.5);
    EXPECT_TRUE(got.front().tracking_valid());
}

// transient_local: a logger that matches late still gets what was written before, per key.
TEST_F(DdsTest, LateReaderGetsEarlierSamplesOfEveryKey) {
    const auto domain = claim_domain(103);
    Participant sender(domain, "pf-test-early-writer");
    auto writer = sender.make_writer<MocapPosePubSubType>(kMocapPose);
    ASSERT_TRUE(writer.write(make_pose(1, 1)));
    ASSERT_TRUE(writer.write(make_pose(2, 1)));
    ASSERT_TRUE(writer.write(make_pose(1, 2)));

    Inbox<MocapPose> inbox;
    Participant receiver(domain, "pf-test-late-reader");
    auto reader = receiver.make_reader<MocapPosePubSubType>(
        kMocapPose, [&](const MocapPose& pose) { inbox.push(pose); });

    std::vector<MocapPose> got;
    ASSERT_TRUE(inbox.wait_for(3, got));
    std::vector<std::pair<std::uint32_t, std::uint64_t>> vehicle_frame;
    for (const auto& pose : got) vehicle_frame.emplace_back(pose.vehicle_id(), pose.frame_number());
    std::sort(vehicle_frame.begin(), vehicle_frame.end());
    const std::vector<std::pair<std::uint32_t, std::uint64_t>> expected{{1, 1}, {1, 2}, {2, 1}};
    EXPECT_EQ(vehicle_frame, expected);
}

TEST_F(DdsTest, HealthKeepsLatestStatePerNode) {
    const auto domain = claim_domain(110);
    Participant services(domain, "pf-test-services");
    HealthPublisher controller(services, 1, "pf-controller");
    HealthPublisher mocap(services, 1, "pf-mocap");
    ASSERT_TRUE(controller.set(pf::msg::HEALTH_STARTING, "waiting"));
    ASSERT_TRUE(controller.set(pf::msg::HEALTH_READY, "all peers matched"));
    ASSERT_TRUE(mocap.set(pf::msg::HEALTH_DEGRADED, "rigid body lost"));
    EXPECT_EQ(controller.state(), pf::msg::HEALTH_READY);

    Inbox<pf::msg::NodeHealth> inbox;
    Participant monitor(domain, "pf-test-monitor");
    auto reader = monitor.make_reader<pf::msg::NodeHealthPubSubType>(
        kHealth, [&](const pf::msg::NodeHealth& h) { inbox.push(h); });

    std::vector<pf::msg::NodeHealth> got;
    ASSERT_TRUE(inbox.wait_for(2, got));
    // KEEP_LAST 1 per key: the STARTING sample was replaced before the monitor existed.
    for (const auto& h : got) {
        EXPECT_EQ(h.pid(), static_cast<std::uint32_t>(::getpid()));
        EXPECT_GT(h.stamp_ns(), 0u);
        if (h.node() == "pf-controller") {
            EXPECT_EQ(h.state(), pf::msg::HEALTH_READY);
            EXPECT_EQ(h.detail(), "all peers matched");
        } else {
            EXPECT_EQ(h.node(), "pf-mocap");
            EXPECT_EQ(h.state(), pf::msg::HEALTH_DEGRADED);
        }
    }
    EXPECT_NE(got[0].node(), got[1].node());
}

TEST_F(DdsTest, UnknownTopicThrows) {
    Participant participant(claim_domain(104), "pf-test-unknown-topic");
    EXPECT_THROW(participant.make_writer<MocapPosePubSubType>("pf/mocap/poses"), DdsError);
    EXPECT_THROW(participant.make_reader<MocapPosePubSubType>("pf/nope", [](const MocapPose&) {}),
                 DdsError);
    EXPECT_EQ(participant.native()->lookup_topicdescription("pf/mocap/poses"), nullptr);
    try {
        participant.make_writer<MocapPosePubSubType>("pf/mocap/poses");
    } catch (const DdsError& e) {
        EXPECT_NE(std::string(e.what()).find("pf/mocap/poses"), std::string::npos) << e.what();
    }
}

TEST_F(DdsTest, TopicKeepsItsFirstType) {
    Participant participant(claim_domain(111), "pf-test-topic-type");
    auto writer = participant.make_writer<pf::msg::ImuStatePubSubType>(kImu);
    auto same_type = participant.make_reader<pf::msg::ImuStatePubSubType>(
        kImu, [](const pf::msg::ImuState&) {});
    EXPECT_TRUE(writer && same_type);
    EXPECT_THROW(participant.make_reader<MocapPosePubSubType>(kImu, [](const MocapPose&) {}),
                 DdsError);
}

TEST(Participant, DomainOutOfRangeThrows) {
    EXPECT_THROW(Participant(233, "pf-test-bad-domain"), DdsError);
}

TEST(Writer, EmptyHandleRefusesToWrite) {
    Writer<MocapPose> writer;
    EXPECT_FALSE(writer);
    EXPECT_FALSE(writer.write(make_pose(1, 1)));
    EXPECT_EQ(writer.matched(), 0);
}

}  // namespace
}  // namespace pf::dds::test
