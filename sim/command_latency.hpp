#pragma once
// Realtime: how long each IMU sample waits for the command that answers it, as the vehicle sees
// it (published -> received, one steady clock), and which periods went unanswered. Storage is
// allocated once, so recording costs the loop no allocation.
#include <cstdint>
#include <mutex>
#include <vector>

namespace pf::sim {

class CommandLatency {
 public:
  // `capacity` latencies are kept (later ones are counted but not kept); `period_ns` maps stamps
  // to periods.
  CommandLatency(std::size_t capacity, uint64_t period_ns);

  // The IMU sample stamped `stamp_ns` went out at `at_ns`. Judges the previous period: missed if
  // its command has not arrived by now (counted once the controller has answered anything).
  void published(uint64_t stamp_ns, int64_t at_ns);
  // A command answering `stamp_ns` arrived at `at_ns`; only the first answer of a period counts.
  void answered(uint64_t stamp_ns, int64_t at_ns);

  struct Summary {
    uint64_t answered = 0;  // periods answered
    uint64_t missed = 0;    // periods whose command came after the next IMU sample, or never
    uint64_t longest_missed_streak = 0;
    double p50_us = 0, p99_us = 0, p999_us = 0, max_us = 0;
  };
  Summary summary() const;

 private:
  struct Slot {
    uint64_t stamp_ns = UINT64_MAX;
    int64_t sent_ns = 0;
    bool answered = false;
  };
  static constexpr std::size_t kRing = 64;
  Slot& slot(uint64_t stamp_ns) { return ring_[(stamp_ns / period_ns_) % kRing]; }

  uint64_t period_ns_;
  mutable std::mutex mutex_;
  Slot ring_[kRing];
  std::vector<double> latencies_us_;
  uint64_t answered_ = 0, missed_ = 0, streak_ = 0, longest_streak_ = 0;
  bool previous_pending_ = false;
  uint64_t previous_stamp_ = 0;
};

}  // namespace pf::sim
