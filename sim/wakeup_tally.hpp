#pragma once
// A periodic loop's own wake-ups, judged as a realtime flight's periods are (CommandLatency):
// period k is "published" when it is due and "answered" when the loop wakes for it. A wake-up a
// whole period late finds the next period already out, so the machine's timer alone loses that
// period, as pf-plant's IMU sample would be followed by the next before its command could come.
#include <cstdint>

#include "sim/command_latency.hpp"

namespace pf::sim {

class WakeupTally {
 public:
  explicit WakeupTally(uint64_t period_ns)
      : period_ns_(period_ns > 0 ? period_ns : 1), latency_(period_ns_) {}

  // The loop woke at `now_ns` for period k, which was due at `due_ns`; the periods after it are
  // due a period apart from there. Calls come in order of k, one per period.
  void woke(uint64_t k, int64_t due_ns, int64_t now_ns);
  CommandLatency::Summary summary() const { return latency_.summary(); }

 private:
  uint64_t period_ns_;
  CommandLatency latency_;
  uint64_t published_ = 0;  // periods already out
};

}  // namespace pf::sim
