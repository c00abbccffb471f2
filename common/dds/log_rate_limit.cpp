#include "dds/log_rate_limit.hpp"

namespace pf::dds {

LogRateLimiter::Decision LogRateLimiter::admit(const std::string& key, Clock::time_point now) {
  auto [it, fresh] = windows_.try_emplace(key);
  Window& w = it->second;
  if (fresh || now - w.start >= window_) {
    w.start = now;
    w.logged = 0;
  }
  if (w.logged >= burst_) {
    ++w.suppressed;
    return {false, 0};
  }
  ++w.logged;
  const uint64_t suppressed = w.suppressed;
  w.suppressed = 0;
  return {true, suppressed};
}

}  // namespace pf::dds
