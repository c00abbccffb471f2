// The stop request is one-way and process-wide, so each case runs in a child process.

#include <csignal>
#include <cstdlib>
#include <thread>

#include <gtest/gtest.h>

#include "dds/participant.hpp"
#include "dds/stop_signal.hpp"
#include "dds/topics.hpp"
#include "dds_test_support.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::dds::test {
namespace {

TEST(StopSignal, SigtermSetsRequested) {
    EXPECT_EXIT(
        {
            StopSignal::install();
            if (StopSignal::requested()) std::exit(3);
            std::raise(SIGTERM);
            // wait_for must return true at once; the bound only stops a broken build hanging.
            std::exit(StopSignal::requested() && StopSignal::wait_for(kGuard) ? 0 : 1);
        },
        ::testing::ExitedWithCode(0), "");
}

TEST(StopSignal, SigintSetsRequested) {
    EXPECT_EXIT(
        {
            StopSignal::install();
            std::raise(SIGINT);
            std::exit(StopSignal::requested() ? 0 : 1);
        },
        ::testing::ExitedWithCode(0), "");
}

TEST(StopSignal, WaitForTimesOutWithoutStop) {
    EXPECT_FALSE(StopSignal::wait_for(std::chrono::milliseconds(1)));
    EXPECT_FALSE(StopSignal::requested());
}

// A thread blocked in wait_for_matched with nothing to match must be released by the stop,
// whether the stop comes before or during the wait. A lost wake-up hangs until ctest's timeout.
TEST_F(DdsTest, SignalReleasesWaitForMatched) {
    const auto domain = claim_domain(108);
    EXPECT_EXIT(
        {
            StopSignal::install();
            Participant participant(domain, "pf-test-stop-wait");
            auto writer = participant.make_writer<pf::msg::SetpointPubSubType>(kSetpoint);
            bool matched = true;
            std::thread waiter([&] { matched = writer.wait_for_matched(1, std::chrono::hours(1)); });
            ::kill(::getpid(), SIGTERM);
            waiter.join();
            std::exit(matched ? 1 : 0);
        },
        ::testing::ExitedWithCode(0), "");
}

TEST_F(DdsTest, RequestReleasesReaderWaitForMatched) {
    const auto domain = claim_domain(109);
    EXPECT_EXIT(
        {
            Participant participant(domain, "pf-test-stop-request");
            auto reader = participant.make_reader<pf::msg::SetpointPubSubType>(
                kSetpoint, [](const pf::msg::Setpoint&) {});
            bool matched = true;
            std::thread waiter([&] { matched = reader.wait_for_matched(1, std::chrono::hours(1)); });
            StopSignal::request();
            waiter.join();
            std::exit(matched ? 1 : 0);
        },
        ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace pf::dds::test
