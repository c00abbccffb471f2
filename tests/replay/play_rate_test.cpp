// play --rate: every recorded sample arrives, in order, with the recorded bytes.
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <vector>

#include "child_process.hpp"
#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "logger/topic_codec.hpp"
#include "mcap/reader.hpp"
#include "mcap/writer.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::replay_test {
namespace {

pf::msg::Setpoint make_setpoint(std::uint64_t i) {
    pf::msg::Setpoint s;
    s.vehicle_id(1);
    s.stamp_ns(i * 10'000'000);
    s.seq(i);
    s.position({0.1 * i, -0.5 * i, 1.0 + 1e-3 * i});
    s.velocity({0.0, 0.25, -0.125});
    s.yaw(0.01 * i);
    return s;
}

TEST(PlayRate, AllMessagesArriveInOrderWithIdenticalBytes) {
    const auto dir = fresh_dir("rate");
    const auto recording = dir / "setpoints.mcap";
    constexpr int kCount = 200;
    pf::logger::TypedCodec<pf::msg::SetpointPubSubType> codec(pf::dds::kSetpoint);
    std::vector<std::vector<std::uint8_t>> sent;
    {
        pf::mcap::Writer writer;
        writer.open(recording);
        const auto schema = writer.add_schema(codec.type_name(), "omgidl", "");
        const auto channel = writer.add_channel(schema, pf::dds::kSetpoint, "cdr");
        for (int i = 0; i < kCount; ++i) {
            const auto message = make_setpoint(i);
            sent.push_back(codec.serialize_cdr(&message));
            const std::uint64_t log_time = 1'000'000'000ull + i * 10'000'000ull;  // 2 s of log time
            writer.write(channel, i, log_time, log_time, reinterpret_cast<const std::byte*>(sent.back().data()),
                         sent.back().size());
        }
        writer.close();
    }

    std::mutex mutex;
    std::condition_variable cv;
    std::vector<pf::msg::Setpoint> received;
    pf::dds::Participant participant(149, "replay-test-reader");
    auto reader = participant.make_reader<pf::msg::SetpointPubSubType>(pf::dds::kSetpoint, [&](const pf::msg::Setpoint& s) {
        std::lock_guard<std::mutex> lock(mutex);
        received.push_back(s);
        cv.notify_all();
    });
    const auto play = run({bin("pf-bag-play"), "play", recording.string(), "--rate", "4", "--domain", "149",
                           "--wait-readers", "1", "--quiet"},
                          dir, std::chrono::seconds(120));
    ASSERT_EQ(play.exit_code, 0) << play.err;
    {
        std::unique_lock<std::mutex> lock(mutex);
        cv.wait_for(lock, std::chrono::seconds(10), [&] { return received.size() >= kCount; });
    }
    participant.close();
    ASSERT_EQ(received.size(), static_cast<std::size_t>(kCount));
    for (int i = 0; i < kCount; ++i) {
        EXPECT_EQ(received[i].seq(), static_cast<std::uint64_t>(i));
        EXPECT_EQ(received[i], make_setpoint(i)) << "sample " << i;
        EXPECT_EQ(codec.serialize_cdr(&received[i]), sent[i]) << "bytes of sample " << i;
    }
}

TEST(PlayRate, UnknownTypeInRecordingIsAOneLineError) {
    const auto dir = fresh_dir("rate_bad");
    const auto recording = dir / "bad.mcap";
    {
        pf::mcap::Writer writer;
        writer.open(recording);
        const auto schema = writer.add_schema("pf::msg::NoSuchType", "omgidl", "");
        const auto channel = writer.add_channel(schema, "pf/setpoint", "cdr");
        const std::byte bytes[8] = {};
        writer.write(channel, 0, 1, 1, bytes, sizeof bytes);
        writer.close();
    }
    const auto play = run({bin("pf-bag-play"), "play", recording.string(), "--domain", "149", "--quiet"}, dir,
                          std::chrono::seconds(60));
    EXPECT_NE(play.exit_code, 0);
    EXPECT_NE(play.err.find("pf::msg::NoSuchType"), std::string::npos) << play.err;
    EXPECT_NE(play.err.find("bad.mcap"), std::string::npos) << play.err;
}

}  // namespace
}  // namespace pf::replay_test
