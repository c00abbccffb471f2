// pf-topic against an in-test publisher: list shows it, echo prints its values, hz measures it.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "child_process.hpp"
#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::replay_test {
namespace {

class TopicTool : public ::testing::Test {
protected:
    explicit TopicTool(std::uint32_t domain = 155) : domain_(domain), participant_{domain, "replay-test-publisher"} {}
    void SetUp() override {
        dir_ = fresh_dir("topic");
        writer_ = participant_.make_writer<pf::msg::SetpointPubSubType>(pf::dds::kSetpoint);
        publisher_ = std::thread([this] {
            pf::msg::Setpoint s;
            s.vehicle_id(7);
            s.position({1.5, -2.25, 3.0});
            s.velocity({0.0, 0.0, 0.0});
            s.yaw(0.5);
            for (std::uint64_t seq = 0; !stop_; ++seq) {
                s.seq(seq);
                s.stamp_ns(seq * 20'000'000);
                writer_.write(s);
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
        });
    }
    void TearDown() override {
        stop_ = true;
        publisher_.join();
        participant_.close();
    }

    std::filesystem::path dir_;
    std::uint32_t domain_;
    pf::dds::Participant participant_;
    pf::dds::Writer<pf::msg::Setpoint> writer_;
    std::atomic<bool> stop_{false};
    std::thread publisher_;
};

// Alone on its domain: ctest runs the other TopicTool tests, each with a publisher, beside it.
class TopicList : public TopicTool {
protected:
    TopicList() : TopicTool(156) {}
};

TEST_F(TopicList, ListShowsTopicTypeAndWriter) {
    const auto r = run({bin("pf-topic"), "list", "--domain", std::to_string(domain_), "--wait", "3"}, dir_,
                       std::chrono::seconds(60));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("pf/setpoint [pf::msg::Setpoint] 1 writer, 0 readers"), std::string::npos) << r.out;
}

TEST_F(TopicTool, EchoOncePrintsPublishedValues) {
    const auto r = run({bin("pf-topic"), "echo", "pf/setpoint", "--once", "--domain", "155"}, dir_, std::chrono::seconds(60));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("vehicle_id: 7\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("position: [1.5, -2.25, 3]\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("yaw: 0.5\n"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("---"), r.out.rfind("---")) << "exactly one sample expected:\n" << r.out;
}

TEST_F(TopicTool, EchoCsvUsesLoggerColumns) {
    const auto r = run({bin("pf-topic"), "echo", "pf/setpoint", "--csv", "--count", "2", "--domain", "155"}, dir_,
                       std::chrono::seconds(60));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.rfind("vehicle_id,source,stamp_ns,seq,position_x,position_y,position_z,velocity_x,velocity_y,velocity_z,yaw,"
                          "priority,released\n", 0),
              0u)
        << r.out;
    EXPECT_NE(r.out.find(",1.5,-2.25,3,0,0,0,0.5,0,0\n"), std::string::npos) << r.out;
}

TEST_F(TopicTool, HzPrintsAverageRate) {
    const auto r = run({bin("pf-topic"), "hz", "pf/setpoint", "--count", "2", "--domain", "155"}, dir_,
                       std::chrono::seconds(60));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::size_t reports = 0;
    for (std::size_t at = r.out.find("average rate: "); at != std::string::npos; at = r.out.find("average rate: ", at + 1)) {
        ++reports;
    }
    EXPECT_EQ(reports, 2u) << r.out;
    EXPECT_NE(r.out.find("\tmin: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(" window: "), std::string::npos) << r.out;
}

TEST_F(TopicTool, UnknownTopicIsAOneLineError) {
    const auto r = run({bin("pf-topic"), "echo", "pf/nope", "--once", "--domain", "155"}, dir_, std::chrono::seconds(60));
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find("unknown topic 'pf/nope'"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

}  // namespace
}  // namespace pf::replay_test
