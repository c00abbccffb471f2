// pf-linkem's DelayLine: the delay, jitter, loss and queue limit a frame meets, decided at arrival.
#include "link_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pf::linkem {
namespace {

constexpr int64_t kMs = 1'000'000;

std::vector<uint8_t> frame(uint8_t tag) { return {tag, 1, 2, 3}; }

TEST(DelayLine, AFrameIsDueExactlyItsDelayAfterItArrived) {
  DelayLine line({.delay_ms = 5.0}, 1);
  ASSERT_TRUE(line.push(frame(7), 100 * kMs));
  EXPECT_EQ(line.next_due_ns(), 105 * kMs);
  EXPECT_FALSE(line.pop_due(105 * kMs - 1));
  const auto out = line.pop_due(105 * kMs);
  ASSERT_TRUE(out);
  EXPECT_EQ((*out)[0], 7);
  EXPECT_FALSE(line.next_due_ns());
  EXPECT_EQ(line.counts().delivered, 1u);
}

TEST(DelayLine, WithoutImpairmentAFrameIsDueAtOnce) {
  DelayLine line({}, 1);
  ASSERT_TRUE(line.push(frame(1), 42));
  EXPECT_EQ(line.next_due_ns(), 42);
}

// Frames far apart (100 ms) meet the delay's normal spread as drawn.
TEST(DelayLine, JitterSpreadsTheDelaysAroundTheMean) {
  DelayLine line({.delay_ms = 10.0, .jitter_ms = 3.0}, 7);
  double sum = 0.0, sum2 = 0.0;
  constexpr int kFrames = 5000;
  for (int i = 0; i < kFrames; ++i) {
    const int64_t now = i * 100 * kMs;
    ASSERT_TRUE(line.push(frame(0), now));
    const int64_t due = *line.next_due_ns();
    ASSERT_TRUE(line.pop_due(due));
    const double delay_ms = static_cast<double>(due - now) / kMs;
    sum += delay_ms;
    sum2 += delay_ms * delay_ms;
  }
  const double mean = sum / kFrames, sd = std::sqrt(sum2 / kFrames - mean * mean);
  EXPECT_NEAR(mean, 10.0, 0.2);
  EXPECT_NEAR(sd, 3.0, 0.2);
}

// Frames close together (10 kHz) against a 3 ms spread: a frame drawn short waits behind the one
// ahead of it, so the order holds and the mean delay grows, as on a link that retransmits.
TEST(DelayLine, JitterNeverReordersFramesCloseTogether) {
  DelayLine line({.delay_ms = 10.0, .jitter_ms = 3.0, .limit = 100000}, 7);
  constexpr int kFrames = 20000;
  for (int i = 0; i < kFrames; ++i) ASSERT_TRUE(line.push(frame(static_cast<uint8_t>(i)), i * kMs / 10));
  int64_t previous_due = 0;
  double sum = 0.0;
  for (int i = 0; i < kFrames; ++i) {
    const int64_t due = *line.next_due_ns();
    EXPECT_GE(due, previous_due);
    previous_due = due;
    const auto out = line.pop_due(due);
    ASSERT_TRUE(out);
    ASSERT_EQ((*out)[0], static_cast<uint8_t>(i)) << "frame " << i << " left out of order";
    sum += static_cast<double>(due - i * kMs / 10) / kMs;
  }
  EXPECT_GT(sum / kFrames, 10.0);
}

TEST(DelayLine, LossDropsTheGivenShareOfFramesAndASeedRepeatsIt) {
  const auto lost_with = [](uint64_t seed) {
    DelayLine line({.loss_pct = 10.0, .limit = 1'000'000}, seed);
    std::vector<bool> lost;
    for (int i = 0; i < 100000; ++i) lost.push_back(!line.push(frame(0), i));
    EXPECT_EQ(line.counts().lost, line.counts().arrived - line.queued());
    return lost;
  };
  const auto a = lost_with(3), b = lost_with(3), c = lost_with(4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  const auto count = std::count(a.begin(), a.end(), true);
  EXPECT_GT(count, 9400);  // 10 000 expected, the binomial's sd is 95
  EXPECT_LT(count, 10600);
}

TEST(DelayLine, AFullQueueDropsTheNewcomerAndCountsIt) {
  DelayLine line({.delay_ms = 1000.0, .limit = 3}, 1);
  for (int i = 0; i < 5; ++i) line.push(frame(static_cast<uint8_t>(i)), 0);
  EXPECT_EQ(line.queued(), 3u);
  EXPECT_EQ(line.counts().overflowed, 2u);
  EXPECT_EQ((*line.pop_due(1000 * kMs))[0], 0);
}

TEST(DelayLine, ANewSettingAppliesToFramesArrivingAfterIt) {
  DelayLine line({.delay_ms = 10.0}, 1);
  line.push(frame(0), 0);
  line.set({.delay_ms = 2.0});
  line.push(frame(1), 1 * kMs);
  // The second would be due at 3 ms, behind the first at 10 ms: order kept.
  EXPECT_EQ((*line.pop_due(10 * kMs))[0], 0);
  EXPECT_EQ(line.next_due_ns(), 10 * kMs);
  line.push(frame(2), 20 * kMs);
  line.pop_due(10 * kMs);
  EXPECT_EQ(line.next_due_ns(), 22 * kMs);
}

TEST(ParseImpairment, ReadsDelayJitterAndLoss) {
  const auto i = parse_impairment("5 1.5 2");
  EXPECT_DOUBLE_EQ(i.delay_ms, 5.0);
  EXPECT_DOUBLE_EQ(i.jitter_ms, 1.5);
  EXPECT_DOUBLE_EQ(i.loss_pct, 2.0);
  EXPECT_DOUBLE_EQ(parse_impairment("  \n").delay_ms, 0.0);
  EXPECT_DOUBLE_EQ(parse_impairment("3\n").delay_ms, 3.0);
}

TEST(ParseImpairment, NamesTheBadWord) {
  const auto message = [](const std::string& text) {
    try {
      parse_impairment(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("5 x"), "jitter 'x': expected a number from 0 to 10000");
  EXPECT_EQ(message("-1"), "delay '-1': expected a number from 0 to 10000");
  EXPECT_EQ(message("1 0 101"), "loss '101': expected a number from 0 to 100");
  EXPECT_EQ(message("nan"), "delay 'nan': expected a number from 0 to 10000");
  EXPECT_EQ(message("1 2 3 4"), "'1 2 3 4': expected DELAY_MS [JITTER_MS [LOSS_PCT]]");
}

}  // namespace
}  // namespace pf::linkem
