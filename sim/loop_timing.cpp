#include "sim/loop_timing.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pf::sim {

LoopTiming LoopTiming::from_rates(double attitude_hz, double position_hz, uint32_t plant_substeps) {
  if (!(attitude_hz > 0.0) || !(position_hz > 0.0) || !std::isfinite(attitude_hz) || !std::isfinite(position_hz)) {
    throw std::invalid_argument("loop rates must be positive and finite");
  }
  if (position_hz > attitude_hz) throw std::invalid_argument("position rate exceeds attitude rate");
  const double period_ns = 1e9 / attitude_hz;
  if (std::abs(period_ns - std::round(period_ns)) > 1e-6) {
    throw std::invalid_argument("attitude rate " + std::to_string(attitude_hz) +
                                " Hz has no whole-nanosecond period");
  }
  const double ratio = attitude_hz / position_hz;
  if (std::abs(ratio - std::round(ratio)) > 1e-9) {
    throw std::invalid_argument("attitude rate must be a whole multiple of the position rate");
  }
  if (plant_substeps == 0) throw std::invalid_argument("plant_substeps must be at least 1");
  LoopTiming t;
  t.attitude_period_ns = static_cast<uint64_t>(std::llround(period_ns));
  t.position_divider = static_cast<uint32_t>(std::llround(ratio));
  t.plant_substeps = plant_substeps;
  return t;
}

uint64_t LoopTiming::steps_for(double duration_s) const {
  return static_cast<uint64_t>(std::llround(duration_s * 1e9 / static_cast<double>(attitude_period_ns)));
}

}  // namespace pf::sim
