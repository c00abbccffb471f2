#include "sim/wakeup_tally.hpp"

namespace pf::sim {

void WakeupTally::woke(uint64_t k, int64_t due_ns, int64_t now_ns) {
  const auto due_of = [&](uint64_t j) {
    return due_ns + static_cast<int64_t>(j - k) * static_cast<int64_t>(period_ns_);
  };
  if (published_ < k) published_ = k;  // a gap in the calls: nothing to judge there
  while (published_ <= k || due_of(published_) <= now_ns) {
    latency_.published(published_ * period_ns_, due_of(published_));
    ++published_;
  }
  latency_.answered(k * period_ns_, now_ns);
}

}  // namespace pf::sim
