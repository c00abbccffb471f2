#include "sim/command_latency.hpp"

#include <gtest/gtest.h>

#include "sim/wakeup_tally.hpp"

namespace pf::sim {
namespace {

constexpr uint64_t kPeriod = 1'000'000;  // 1 kHz

TEST(CommandLatency, MeasuresPublishedToReceivedAndIgnoresRepeatedAnswers) {
  CommandLatency latency(kPeriod);
  for (uint64_t k = 0; k < 10; ++k) {
    const int64_t sent = static_cast<int64_t>(k * kPeriod);
    latency.published(k * kPeriod, sent);
    latency.answered(k * kPeriod, sent + 100'000 + static_cast<int64_t>(k) * 1'000);  // 100..109 us
    latency.answered(k * kPeriod, sent + 900'000);                                    // a repeat
  }
  const auto s = latency.summary();
  EXPECT_EQ(s.answered, 10u);
  EXPECT_EQ(s.missed, 0u);
  EXPECT_DOUBLE_EQ(s.p50_us, 104.0);
  EXPECT_DOUBLE_EQ(s.max_us, 109.0);
}

TEST(CommandLatency, APeriodUnansweredWhenTheNextGoesOutIsMissedAndStreaksAreKept) {
  CommandLatency latency(kPeriod);
  latency.published(0, 0);  // before the controller answers anything: not judged
  latency.published(kPeriod, 1'000'000);
  latency.answered(kPeriod, 1'200'000);
  for (uint64_t k = 2; k < 6; ++k)
    latency.published(k * kPeriod, static_cast<int64_t>(k * kPeriod));  // 2..4 missed
  latency.answered(5 * kPeriod, 5'100'000);
  latency.published(6 * kPeriod, 6'000'000);
  latency.answered(2 * kPeriod, 6'500'000);  // late beyond the judgement: still a latency sample
  const auto s = latency.summary();
  EXPECT_EQ(s.missed, 3u);
  EXPECT_EQ(s.longest_missed_streak, 3u);
  EXPECT_EQ(s.answered, 3u);
  EXPECT_DOUBLE_EQ(s.max_us, 4500.0);
}

TEST(CommandLatency, LongLatenciesLandInCoarseBinsAndTheMaximumStaysExact) {
  CommandLatency latency(kPeriod);
  const int64_t answers_us[] = {50, 50, 12'345, 2'500'000};
  for (uint64_t k = 0; k < 4; ++k) {
    latency.published(k * kPeriod, 0);
    latency.answered(k * kPeriod, answers_us[k] * 1'000);
  }
  const auto s = latency.summary();
  EXPECT_EQ(s.answered, 4u);
  EXPECT_DOUBLE_EQ(s.p50_us, 50.0);
  EXPECT_DOUBLE_EQ(s.p99_us, 2'500'000.0) << "beyond the last bin: the maximum";
  EXPECT_DOUBLE_EQ(s.max_us, 2'500'000.0);
  CommandLatency three(kPeriod);
  for (uint64_t k = 0; k < 3; ++k) {
    three.published(k * kPeriod, 0);
    three.answered(k * kPeriod, 12'345'000);
  }
  EXPECT_DOUBLE_EQ(three.summary().p50_us, 12'300.0) << "100 us bins above 10 ms";
}

TEST(WakeupTally, AWakeUpThreeAndAHalfPeriodsLateLosesThreeAndTheCatchUpNoMore) {
  // Periods due every kPeriod from 0; the loop wakes 10 us late, except for period 10, which it
  // wakes for 3.5 periods late; it then runs the overdue ones back to back, as pf-plant does.
  WakeupTally tally(kPeriod);
  const int64_t p = static_cast<int64_t>(kPeriod);
  for (uint64_t k = 0; k < 10; ++k)
    tally.woke(k, static_cast<int64_t>(k) * p, static_cast<int64_t>(k) * p + 10'000);
  const int64_t stalled_until = 10 * p + 7 * p / 2;
  for (uint64_t k = 10; k < 14; ++k)
    tally.woke(k, static_cast<int64_t>(k) * p, stalled_until + static_cast<int64_t>(k - 10));
  for (uint64_t k = 14; k < 20; ++k)
    tally.woke(k, static_cast<int64_t>(k) * p, static_cast<int64_t>(k) * p + 10'000);
  const auto s = tally.summary();
  EXPECT_EQ(s.answered, 20u);
  EXPECT_EQ(s.missed, 3u)
      << "10, 11 and 12 find their successor out; 13 is answered half a period late, in time";
  EXPECT_EQ(s.longest_missed_streak, 3u);
  EXPECT_NEAR(s.max_us, 3.5 * static_cast<double>(kPeriod) * 1e-3, 0.01);
  EXPECT_DOUBLE_EQ(s.p50_us, 10.0);
}

TEST(WakeupTally, OnTimeWakeUpsLoseNothing) {
  WakeupTally tally(kPeriod);
  for (uint64_t k = 0; k < 1000; ++k) {
    const int64_t due = static_cast<int64_t>(k * kPeriod);
    tally.woke(k, due, due + static_cast<int64_t>(kPeriod) - 1);  // a nanosecond before the next is due
  }
  EXPECT_EQ(tally.summary().missed, 0u);
  EXPECT_EQ(tally.summary().answered, 1000u);
}

}  // namespace
}  // namespace pf::sim
