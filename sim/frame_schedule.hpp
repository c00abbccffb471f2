#pragma once
// When a sampled sensor (a mocap system at its frame rate) takes a frame, given the stamps of the
// plant's steps: at the first stamp at or after each frame time m * period. A period that is a
// whole number of steps frames exactly on its grid; another (120 Hz, OptiTrack's usual rate, on a
// 500 Hz plant) frames at the step after each frame time: the steps a lockstep lookahead of "next
// grid time" names, so the plant asks exactly when a frame comes.
#include <cstdint>

namespace pf::sim {

class FrameSchedule {
 public:
  explicit FrameSchedule(uint64_t period_ns);  // throws std::invalid_argument on 0

  bool due(uint64_t stamp_ns) const { return stamp_ns >= next_ns_; }
  // The frame time the next frame is taken at (or at the first step after).
  uint64_t next_ns() const { return next_ns_; }
  // Takes the frame at stamp_ns (where due); the next is due at the first grid time after it, by
  // the lockstep lookahead's own grid rule, so a mocap's promise and its frames cannot differ.
  void take(uint64_t stamp_ns);

  // The period of a rate [Hz], to the nearest nanosecond (8 333 333 ns at 120 Hz).
  static uint64_t period_of(double rate_hz);  // throws std::invalid_argument unless 0 < rate < 1 GHz

 private:
  uint64_t period_ns_;
  uint64_t next_ns_ = 0;
};

}  // namespace pf::sim
