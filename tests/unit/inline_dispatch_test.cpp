// InlineDispatch: the serialisation that lets services handle samples on DDS threads.
#include "support/inline_dispatch.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

using pf::service::InlineDispatch;
using namespace std::chrono_literals;

TEST(InlineDispatch, RunsOneHandlerAtATimeFromManyThreads) {
  InlineDispatch dispatch;
  std::atomic<int> inside{0};
  std::atomic<int> overlaps{0};
  long counter = 0;  // not atomic: only the dispatch's exclusion keeps it right
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 20000; ++i) {
        dispatch.run([&] {
          if (inside.fetch_add(1) != 0) overlaps.fetch_add(1);
          ++counter;
          inside.fetch_sub(1);
        });
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(overlaps.load(), 0);
  EXPECT_EQ(counter, 80000);
}

TEST(InlineDispatch, FinishFromAHandlerWakesTheWaiterAndStopsLaterHandlers) {
  InlineDispatch dispatch;
  std::atomic<bool> finished_seen{false};
  std::thread waiter([&] { finished_seen = dispatch.wait_finished(10s); });
  std::this_thread::sleep_for(20ms);
  const auto start = std::chrono::steady_clock::now();
  dispatch.run([&] { dispatch.finish(); });
  waiter.join();
  EXPECT_TRUE(finished_seen.load());
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s) << "the waiter was woken, not timed out";
  bool ran = false;
  dispatch.run([&] { ran = true; });
  EXPECT_FALSE(ran) << "nothing runs after the end";
}

TEST(InlineDispatch, CloseFromOutsideStopsHandlers) {
  InlineDispatch dispatch;
  int runs = 0;
  dispatch.run([&] { ++runs; });
  dispatch.close();
  dispatch.run([&] { ++runs; });
  EXPECT_EQ(runs, 1);
  EXPECT_TRUE(dispatch.wait_finished(0s));
}

TEST(InlineDispatch, WaitReturnsFalseWhenNothingFinished) {
  InlineDispatch dispatch;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(dispatch.wait_finished(30ms));
  EXPECT_GE(std::chrono::steady_clock::now() - start, 30ms);
}
