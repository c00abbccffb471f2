#pragma once
// Realtime: how long each IMU sample waits for the command that answers it, as the vehicle sees
// it (published -> received, one steady clock), and which periods went unanswered. A fixed
// histogram (1 us bins to 10 ms, 100 us bins to 1 s) holds the latencies, so recording costs the
// loop no allocation and the process no memory growth however long it flies.
#include <array>
#include <cstdint>
#include <mutex>

namespace pf::sim {

class CommandLatency {
 public:
  // `period_ns` maps stamps to periods.
  explicit CommandLatency(uint64_t period_ns);

  // The IMU sample stamped `stamp_ns` went out at `at_ns`. Judges the previous period: missed if
  // its command has not arrived by now (counted once the controller has answered anything).
  void published(uint64_t stamp_ns, int64_t at_ns);
  // A command answering `stamp_ns` arrived at `at_ns`; only the first answer of a period counts.
  void answered(uint64_t stamp_ns, int64_t at_ns);

  struct Summary {
    uint64_t answered = 0;  // periods answered
    uint64_t missed = 0;    // periods whose command came after the next IMU sample, or never
    uint64_t longest_missed_streak = 0;
    // Percentiles are the lower edge of their histogram bin; the maximum is exact.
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
  static constexpr std::size_t kFineBins = 10'000;   // 1 us each, to 10 ms
  static constexpr std::size_t kCoarseBins = 9'900;  // 100 us each, to 1 s
  Slot& slot(uint64_t stamp_ns) { return ring_[(stamp_ns / period_ns_) % kRing]; }
  static std::size_t bin_of(double us);
  static double lower_edge_us(std::size_t bin);

  uint64_t period_ns_;
  mutable std::mutex mutex_;
  std::array<Slot, kRing> ring_{};
  std::array<uint32_t, kFineBins + kCoarseBins + 1> histogram_{};  // the last bin: 1 s and more
  double max_us_ = 0.0;
  uint64_t answered_ = 0, missed_ = 0, streak_ = 0, longest_streak_ = 0;
  bool previous_pending_ = false;
  uint64_t previous_stamp_ = 0;
};

}  // namespace pf::sim
