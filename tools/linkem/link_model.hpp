#pragma once
// One direction of an emulated link: what netem's delay, jitter and loss do to a frame, decided
// when the frame arrives. Pure (no sockets, no clock of its own), so that it is unit-tested and the
// emulator only moves bytes. Frames leave in the order they came (a frame is never due before the
// one ahead of it): jitter stretches the queue instead of reordering it, as a Wi-Fi link that
// retransmits does. So, unlike netem's jitter, frames that come faster than the spread meet a
// mean delay above the set one (the benchmarks use none).
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace pf::linkem {

struct Impairment {
  double delay_ms = 0.0;     // one way
  double jitter_ms = 0.0;    // standard deviation of a normal spread around the delay
  double loss_pct = 0.0;     // each frame lost independently
  std::size_t limit = 1000;  // frames queued at most (netem's default): the tail is dropped beyond
};

// "DELAY_MS [JITTER_MS [LOSS_PCT]]" or an empty text (no impairment). Throws std::invalid_argument
// with the offending word on anything else (negative, not a number, loss above 100).
Impairment parse_impairment(const std::string& text);
std::string describe(const Impairment& impairment);

class DelayLine {
 public:
  DelayLine(Impairment impairment, uint64_t seed);
  void set(const Impairment& impairment) { impairment_ = impairment; }
  const Impairment& impairment() const { return impairment_; }

  // A frame arrived at `now_ns`: queued with its due time, or dropped (lost, or queue full).
  bool push(std::vector<uint8_t> frame, int64_t now_ns);
  // When the head is due, if anything is queued.
  std::optional<int64_t> next_due_ns() const;
  // The head if it is due at `now_ns`.
  std::optional<std::vector<uint8_t>> pop_due(int64_t now_ns);
  std::size_t queued() const { return queue_.size(); }

  struct Counts {
    uint64_t arrived = 0, lost = 0, overflowed = 0, delivered = 0;
  };
  const Counts& counts() const { return counts_; }

 private:
  struct Entry {
    int64_t due_ns;
    std::vector<uint8_t> frame;
  };
  Impairment impairment_;
  std::mt19937_64 random_;
  std::deque<Entry> queue_;
  int64_t last_due_ns_ = INT64_MIN;
  Counts counts_;
};

}  // namespace pf::linkem
