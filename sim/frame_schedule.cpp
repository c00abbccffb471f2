#include "sim/frame_schedule.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "lockstep/lookahead.hpp"

namespace pf::sim {

FrameSchedule::FrameSchedule(uint64_t period_ns) : period_ns_(period_ns) {
  if (period_ns == 0) throw std::invalid_argument("a frame period is longer than 0 ns");
}

void FrameSchedule::take(uint64_t stamp_ns) { next_ns_ = lockstep::next_on_grid(stamp_ns, period_ns_, 0); }

uint64_t FrameSchedule::period_of(double rate_hz) {
  if (!(rate_hz > 0.0) || rate_hz >= 1e9)
    throw std::invalid_argument("a frame rate is more than 0 and less than 1 GHz, not " +
                                std::to_string(rate_hz));
  return static_cast<uint64_t>(std::llround(1e9 / rate_hz));
}

}  // namespace pf::sim
