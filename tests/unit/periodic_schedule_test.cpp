#include "sim/periodic_schedule.hpp"

#include <gtest/gtest.h>

namespace pf::sim {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;
using TimePoint = PeriodicSchedule::Clock::time_point;

const TimePoint kStart{std::chrono::seconds(100)};

TEST(PeriodicSchedule, PeriodsAreDueAPeriodApartWhateverTheWorkTook) {
  PeriodicSchedule s(milliseconds(1), kStart);
  EXPECT_EQ(s.due(), kStart);
  // Done 300 us into the first period, then 900 us into the second: no drift either way.
  EXPECT_FALSE(s.advance(kStart + microseconds(300)));
  EXPECT_EQ(s.due(), kStart + milliseconds(1));
  EXPECT_FALSE(s.advance(kStart + microseconds(1900)));
  EXPECT_EQ(s.due(), kStart + milliseconds(2));
  EXPECT_EQ(s.overruns(), 0u);
}

TEST(PeriodicSchedule, TenPeriodsBehindCatchesUpAndElevenStartsAgainFromNow) {
  PeriodicSchedule behind(milliseconds(1), kStart);
  // Next due at +1 ms; ten periods past it is still caught up, period by period.
  EXPECT_FALSE(behind.advance(kStart + milliseconds(11)));
  EXPECT_EQ(behind.due(), kStart + milliseconds(1));
  EXPECT_EQ(behind.overruns(), 0u);

  PeriodicSchedule overrun(milliseconds(1), kStart);
  const TimePoint now = kStart + milliseconds(11) + microseconds(1);
  const auto late = overrun.advance(now);
  ASSERT_TRUE(late);
  EXPECT_EQ(*late, milliseconds(10) + microseconds(1));
  EXPECT_EQ(overrun.due(), now);
  EXPECT_EQ(overrun.overruns(), 1u);
  EXPECT_FALSE(overrun.advance(now + microseconds(10)));
  EXPECT_EQ(overrun.due(), now + milliseconds(1));
}

}  // namespace
}  // namespace pf::sim
