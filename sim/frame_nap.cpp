#include "sim/frame_nap.hpp"

#include <algorithm>

namespace pf::sim {

std::chrono::nanoseconds FrameNap::after(uint64_t stamp_ns, int64_t now_ns, uint64_t needed_ns) {
  if (last_stamp_ns_ && stamp_ns < *last_stamp_ns_) {
    min_offset_ns_.reset();  // stamps went back: a new run of the plant
    step_ns_ = 0;
  } else if (last_stamp_ns_ && stamp_ns > *last_stamp_ns_) {
    step_ns_ = stamp_ns - *last_stamp_ns_;
  }
  last_stamp_ns_ = stamp_ns;
  const int64_t offset = now_ns - static_cast<int64_t>(stamp_ns);
  min_offset_ns_ = std::min(min_offset_ns_.value_or(offset), offset);
  if (step_ns_ == 0 || needed_ns <= stamp_ns) return std::chrono::nanoseconds(0);
  const int64_t wake_ns =
      static_cast<int64_t>(needed_ns) + *min_offset_ns_ - static_cast<int64_t>(margin_steps_ * step_ns_);
  if (wake_ns <= now_ns) return std::chrono::nanoseconds(0);
  return std::min(std::chrono::nanoseconds(wake_ns - now_ns), max_nap_);
}

}  // namespace pf::sim
