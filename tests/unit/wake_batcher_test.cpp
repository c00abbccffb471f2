#include "logger/wake_batcher.hpp"

#include <gtest/gtest.h>

namespace {

using pf::logger::WakeBatcher;
using std::chrono::microseconds;

TEST(WakeBatcher, AnIdleThreadSleepsOnePeriodADrainingOneNever) {
  const WakeBatcher batcher(microseconds(1000), microseconds(50));
  const auto t0 = WakeBatcher::Clock::time_point{} + std::chrono::seconds(10);
  WakeBatcher::ThreadState thread;
  thread.last_end = t0;
  thread.last_sleep_end = t0 - std::chrono::seconds(1);
  EXPECT_EQ(batcher.sleep_before(thread, t0 + microseconds(20)), microseconds(0)) << "the next queued sample";
  EXPECT_EQ(batcher.sleep_before(thread, t0 + microseconds(300)), microseconds(1000)) << "woken from waiting";
  thread.last_sleep_end = t0;
  EXPECT_EQ(batcher.sleep_before(thread, t0 + microseconds(200)), microseconds(0))
      << "awake at least a quarter period after a sleep";
  EXPECT_EQ(batcher.sleep_before(thread, t0 + microseconds(260)), microseconds(1000));
}

TEST(WakeBatcher, PeriodZeroNeverSleeps) {
  const WakeBatcher batcher(microseconds(0));
  WakeBatcher::ThreadState thread;
  EXPECT_EQ(batcher.sleep_before(thread, WakeBatcher::Clock::now()), microseconds(0));
}

}  // namespace
