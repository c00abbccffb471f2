#pragma once

// Shared helpers of the DDS tests: a fixture that hands out one DDS domain per test and cleans
// up shared-memory leftovers of that domain only, and an inbox that collects reader samples.

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace pf::dds::test {

// A generous bound that only turns a hang into a failure; no test asserts on durations.
inline constexpr std::chrono::seconds kGuard{30};

class DdsTest : public ::testing::Test {
 protected:
  // Every test uses its own domain in 100..119, 129 or 138 (ctest runs tests in parallel, and the domain
  // separates UDP ports and SHM names). Call before creating participants.
  std::uint32_t claim_domain(std::uint32_t domain);
  void TearDown() override;

 private:
  std::vector<std::uint32_t> domains_;
  std::set<std::string> shm_before_;
};

// True for "UDPv4:127.0.0.1:<port>" and "SHM:<port>", the only locators passiflight may announce.
bool is_loopback_or_shm(const std::string& locator);

template <class T>
class Inbox {
 public:
  void push(const T& sample) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      samples_.push_back(sample);
    }
    changed_.notify_all();
  }

  // Waits until at least n samples arrived (false after kGuard) and returns a copy of them.
  bool wait_for(std::size_t n, std::vector<T>& out) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool ok = changed_.wait_for(lock, kGuard, [&] { return samples_.size() >= n; });
    out = samples_;
    return ok;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<T> samples_;
};

}  // namespace pf::dds::test
