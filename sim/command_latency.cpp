#include "sim/command_latency.hpp"

#include <algorithm>
#include <cmath>

namespace pf::sim {

CommandLatency::CommandLatency(std::size_t capacity, uint64_t period_ns)
    : period_ns_(period_ns > 0 ? period_ns : 1) {
  latencies_us_.reserve(capacity);
}

void CommandLatency::published(uint64_t stamp_ns, int64_t at_ns) {
  std::lock_guard lock(mutex_);
  if (previous_pending_ && answered_ > 0) {
    const Slot& previous = slot(previous_stamp_);
    if (previous.stamp_ns == previous_stamp_ && !previous.answered) {
      ++missed_;
      longest_streak_ = std::max(longest_streak_, ++streak_);
    } else {
      streak_ = 0;
    }
  }
  Slot& s = slot(stamp_ns);
  s = {stamp_ns, at_ns, false};
  previous_pending_ = true;
  previous_stamp_ = stamp_ns;
}

void CommandLatency::answered(uint64_t stamp_ns, int64_t at_ns) {
  std::lock_guard lock(mutex_);
  Slot& s = slot(stamp_ns);
  if (s.stamp_ns != stamp_ns || s.answered) return;
  s.answered = true;
  ++answered_;
  if (latencies_us_.size() < latencies_us_.capacity())
    latencies_us_.push_back(static_cast<double>(at_ns - s.sent_ns) * 1e-3);
}

CommandLatency::Summary CommandLatency::summary() const {
  std::vector<double> sorted;
  Summary out;
  {
    std::lock_guard lock(mutex_);
    sorted = latencies_us_;
    out.answered = answered_;
    out.missed = missed_;
    out.longest_missed_streak = longest_streak_;
  }
  if (sorted.empty()) return out;
  std::sort(sorted.begin(), sorted.end());
  auto at = [&](double p) {
    return sorted[std::min(sorted.size() - 1,
                           static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())) - 1))];
  };
  out.p50_us = at(0.5);
  out.p99_us = at(0.99);
  out.p999_us = at(0.999);
  out.max_us = sorted.back();
  return out;
}

}  // namespace pf::sim
