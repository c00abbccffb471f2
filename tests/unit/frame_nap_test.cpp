#include "sim/frame_nap.hpp"

#include <gtest/gtest.h>

namespace pf::sim {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;

constexpr uint64_t kMs = 1'000'000;
constexpr int64_t kWallStart = 5'000 * static_cast<int64_t>(kMs);  // wall = stamp + 5 s + delay

int64_t wall(uint64_t stamp_ns, int64_t delay_ns) {
  return kWallStart + static_cast<int64_t>(stamp_ns) + delay_ns;
}

TEST(FrameNap, SleepsUntilTwoStepsBeforeTheNextFramesSample) {
  FrameNap nap(milliseconds(50));
  // 1 kHz plant, 100 µs transport delay, next frame's sample stamped 10 ms.
  EXPECT_EQ(nap.after(0, wall(0, 100'000), 10 * kMs), nanoseconds(0)) << "no step spacing known yet";
  EXPECT_EQ(nap.after(1 * kMs, wall(1 * kMs, 100'000), 10 * kMs), milliseconds(7));
  // Woken at 8.1 ms: the samples of 2 to 7 ms queued up meanwhile and are taken back to back.
  for (uint64_t s = 2; s <= 7; ++s) {
    const int64_t now = wall(8 * kMs, 100'000) + static_cast<int64_t>(s) * 10'000;
    EXPECT_EQ(nap.after(s * kMs, now, 10 * kMs), nanoseconds(0)) << "the queued sample of " << s << " ms";
  }
  EXPECT_EQ(nap.after(8 * kMs, wall(8 * kMs, 150'000), 10 * kMs), nanoseconds(0));
  EXPECT_EQ(nap.after(9 * kMs, wall(9 * kMs, 100'000), 10 * kMs), nanoseconds(0));
  // The frame taken at 10 ms; the next needs 20 ms.
  EXPECT_EQ(nap.after(10 * kMs, wall(10 * kMs, 100'000), 20 * kMs), milliseconds(8));
}

TEST(FrameNap, ASampleHandledLateSleepsOnlyUntilItsPredecessorsScheduleSays) {
  FrameNap nap(milliseconds(50));
  nap.after(0, wall(0, 100'000), 10 * kMs);
  nap.after(1 * kMs, wall(1 * kMs, 100'000), 10 * kMs);
  // Handled 3 ms late (the thread was not scheduled): it wakes at 8.1 ms of wall all the same.
  EXPECT_EQ(nap.after(2 * kMs, wall(2 * kMs, 3'100'000), 10 * kMs), milliseconds(3));
}

TEST(FrameNap, NeverLongerThanItsCapAndNothingForAFrameDueNow) {
  FrameNap nap(milliseconds(4));
  nap.after(0, wall(0, 0), 100 * kMs);
  EXPECT_EQ(nap.after(1 * kMs, wall(1 * kMs, 0), 100 * kMs), milliseconds(4));
  EXPECT_EQ(nap.after(2 * kMs, wall(2 * kMs, 0), 2 * kMs), nanoseconds(0)) << "needed is this sample";
  EXPECT_EQ(nap.after(3 * kMs, wall(3 * kMs, 0), 5 * kMs), nanoseconds(0)) << "within the margin";
  EXPECT_EQ(nap.after(4 * kMs, wall(4 * kMs, 0), 7 * kMs), milliseconds(1));
}

TEST(FrameNap, StampsThatGoBackStartAfresh) {
  FrameNap nap(milliseconds(50));
  nap.after(100 * kMs, wall(100 * kMs, 0), 110 * kMs);
  nap.after(101 * kMs, wall(101 * kMs, 0), 110 * kMs);
  // A new plant run stamps from 0 again, a minute later on the wall clock.
  const int64_t later = 60'000 * static_cast<int64_t>(kMs);
  EXPECT_EQ(nap.after(0, wall(0, later), 10 * kMs), nanoseconds(0));
  EXPECT_EQ(nap.after(1 * kMs, wall(1 * kMs, later), 10 * kMs), milliseconds(7));
}

}  // namespace
}  // namespace pf::sim
