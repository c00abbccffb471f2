#include "sim/command_latency.hpp"

#include <algorithm>
#include <cmath>

namespace pf::sim {

CommandLatency::CommandLatency(uint64_t period_ns) : period_ns_(period_ns > 0 ? period_ns : 1) {}

std::size_t CommandLatency::bin_of(double us) {
  if (us < 0.0) us = 0.0;
  if (us < static_cast<double>(kFineBins)) return static_cast<std::size_t>(us);
  const double coarse = (us - static_cast<double>(kFineBins)) / 100.0;
  if (coarse >= static_cast<double>(kCoarseBins)) return kFineBins + kCoarseBins;
  return kFineBins + static_cast<std::size_t>(coarse);
}

double CommandLatency::lower_edge_us(std::size_t bin) {
  if (bin < kFineBins) return static_cast<double>(bin);
  return static_cast<double>(kFineBins) + 100.0 * static_cast<double>(bin - kFineBins);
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
  slot(stamp_ns) = {stamp_ns, at_ns, false};
  previous_pending_ = true;
  previous_stamp_ = stamp_ns;
}

void CommandLatency::answered(uint64_t stamp_ns, int64_t at_ns) {
  std::lock_guard lock(mutex_);
  Slot& s = slot(stamp_ns);
  if (s.stamp_ns != stamp_ns || s.answered) return;
  s.answered = true;
  ++answered_;
  const double us = static_cast<double>(at_ns - s.sent_ns) * 1e-3;
  ++histogram_[bin_of(us)];
  max_us_ = std::max(max_us_, us);
}

CommandLatency::Summary CommandLatency::summary() const {
  std::lock_guard lock(mutex_);
  Summary out;
  out.answered = answered_;
  out.missed = missed_;
  out.longest_missed_streak = longest_streak_;
  out.max_us = max_us_;
  if (answered_ == 0) return out;
  auto at = [&](double p) {
    const auto rank = static_cast<uint64_t>(std::ceil(p * static_cast<double>(answered_)));
    uint64_t seen = 0;
    for (std::size_t b = 0; b < histogram_.size(); ++b) {
      seen += histogram_[b];
      if (seen >= rank) return b + 1 == histogram_.size() ? max_us_ : lower_edge_us(b);
    }
    return max_us_;
  };
  out.p50_us = at(0.5);
  out.p99_us = at(0.99);
  out.p999_us = at(0.999);
  return out;
}

}  // namespace pf::sim
