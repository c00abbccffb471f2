#pragma once
// Bounds how many lines one source of messages may log: `burst` per window, the rest counted and
// reported with the next line let through. Fast DDS warns once per malformed datagram it receives;
// without a bound a flood of them fills the disk of the vehicle's computer.
#include <chrono>
#include <cstdint>
#include <map>
#include <string>

namespace pf::dds {

class LogRateLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  LogRateLimiter(uint32_t burst, Clock::duration window) : burst_(burst), window_(window) {}

  struct Decision {
    bool log = false;
    uint64_t suppressed_before = 0;  // lines of this key dropped since the last one logged
  };

  Decision admit(const std::string& key, Clock::time_point now);

 private:
  struct Window {
    Clock::time_point start{};
    uint32_t logged = 0;
    uint64_t suppressed = 0;
  };
  uint32_t burst_;
  Clock::duration window_;
  std::map<std::string, Window> windows_;
};

}  // namespace pf::dds
