#include "sim/frame_schedule.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "lockstep/lookahead.hpp"

namespace pf::sim {
namespace {

constexpr uint64_t kStep = 2'000'000;  // a 500 Hz plant

// The step stamps at which a sensor with this period frames over `steps` steps.
std::vector<uint64_t> frames(uint64_t period_ns, int steps) {
  FrameSchedule schedule(period_ns);
  std::vector<uint64_t> out;
  for (int k = 0; k < steps; ++k) {
    const uint64_t stamp = k * kStep;
    if (!schedule.due(stamp)) continue;
    schedule.take(stamp);
    out.push_back(stamp);
  }
  return out;
}

TEST(FrameSchedule, APeriodOfWholeStepsFramesOnItsGrid) {
  EXPECT_EQ(frames(10'000'000, 15), (std::vector<uint64_t>{0, 10'000'000, 20'000'000}));
}

TEST(FrameSchedule, OtherRatesFrameAtTheStepAfterEachFrameTimeAndKeepTheirRate) {
  const uint64_t period = FrameSchedule::period_of(120.0);
  EXPECT_EQ(period, 8'333'333u);
  // 8.33, 16.67, 25.0 ms -> the steps at 10, 18, 26 ms
  EXPECT_EQ(frames(period, 14), (std::vector<uint64_t>{0, 10'000'000, 18'000'000, 26'000'000}));
  // One second of a 500 Hz plant: 120 frames, as the rate says.
  EXPECT_EQ(frames(period, 500).size(), 120u);
}

TEST(FrameSchedule, TheLookaheadOfANextFrameNamesTheStepThatFrames) {
  // What the plant asks (the first step at or after the sensor's announced next frame time) is
  // exactly where the schedule frames: no sensing round is wasted, none is missed.
  const uint64_t period = FrameSchedule::period_of(120.0);
  FrameSchedule schedule(period);
  uint64_t next_publish = 0;
  for (int k = 0; k < 1000; ++k) {
    const uint64_t stamp = k * kStep;
    const bool asked = stamp >= next_publish;
    ASSERT_EQ(asked, schedule.due(stamp)) << "step " << k;
    if (!asked) continue;
    schedule.take(stamp);
    next_publish = lockstep::next_on_grid(stamp, period, 0);
  }
}

TEST(FrameSchedule, RatesThatCannotBeAreRefused) {
  EXPECT_THROW(FrameSchedule::period_of(0.0), std::invalid_argument);
  EXPECT_THROW(FrameSchedule::period_of(-5.0), std::invalid_argument);
  EXPECT_THROW(FrameSchedule(0), std::invalid_argument);
}

}  // namespace
}  // namespace pf::sim
