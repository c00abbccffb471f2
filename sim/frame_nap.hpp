#pragma once
// A realtime mocap reads the plant's truth at the plant's rate (500 Hz to 4 kHz) but frames at
// its own (100 Hz): a receive thread woken for every sample costs the plant's writes a wake-up
// and takes a core from the control loop at every step. So after each sample it sleeps until
// shortly before the sample its next frame needs is due: the samples meanwhile queue up in its
// socket without waking anybody, it takes them back to back when it wakes, and the frame's
// sample finds it awake. Pure arithmetic: the caller sleeps.
#include <chrono>
#include <cstdint>
#include <optional>

namespace pf::sim {

class FrameNap {
 public:
  // Wakes `margin_steps` plant steps before the needed sample is due, and never sleeps longer
  // than `max_nap`, whatever the stamps say.
  explicit FrameNap(std::chrono::nanoseconds max_nap, uint64_t margin_steps = 2)
      : max_nap_(max_nap), margin_steps_(margin_steps) {}

  // The sample stamped `stamp_ns` (vehicle time) was handled at `now_ns` (wall time); the next
  // sample a frame needs is stamped `needed_ns`. Returns how long to sleep now (0: stay awake).
  // Vehicle time runs at wall rate in realtime: the smallest wall - stamp offset seen is the
  // transport's delay, and a sample handled later than that (from a queue) does not make it
  // oversleep. A plant that falls behind its schedule only makes the offsets larger, and the nap
  // shorter.
  std::chrono::nanoseconds after(uint64_t stamp_ns, int64_t now_ns, uint64_t needed_ns);

 private:
  std::chrono::nanoseconds max_nap_;
  uint64_t margin_steps_;
  std::optional<uint64_t> last_stamp_ns_;
  uint64_t step_ns_ = 0;                  // the latest spacing of two stamps
  std::optional<int64_t> min_offset_ns_;  // wall - stamp, smallest seen
};

}  // namespace pf::sim
