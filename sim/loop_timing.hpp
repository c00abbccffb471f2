#pragma once
// The sampled-data schedule shared by the in-process simulation and the distributed stack: one
// plant step per attitude period (split into substeps), the position loop every N-th step, all
// stamps as integer nanoseconds so every process computes the same times.
#include <cstdint>

namespace pf::sim {

struct LoopTiming {
  uint64_t attitude_period_ns = 250'000;
  uint32_t position_divider = 1;  // position loop on steps that are multiples of this
  uint32_t plant_substeps = 1;

  // Throws std::invalid_argument unless the attitude rate is a whole multiple of the position
  // rate and the attitude period is a whole number of nanoseconds.
  static LoopTiming from_rates(double attitude_hz, double position_hz, uint32_t plant_substeps = 1);

  bool position_due(uint64_t step) const { return step % position_divider == 0; }
  uint64_t stamp_ns(uint64_t step) const { return step * attitude_period_ns; }
  double time_s(uint64_t step) const { return static_cast<double>(stamp_ns(step)) * 1e-9; }
  double attitude_period_s() const { return static_cast<double>(attitude_period_ns) * 1e-9; }
  double position_period_s() const { return attitude_period_s() * position_divider; }
  double plant_dt_s() const { return attitude_period_s() / plant_substeps; }
  uint64_t steps_for(double duration_s) const;
};

}  // namespace pf::sim
