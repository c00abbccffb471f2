#include "sim/periodic_schedule.hpp"

namespace pf::sim {

std::optional<std::chrono::nanoseconds> PeriodicSchedule::advance(Clock::time_point now) {
  due_ += period_;
  if (now <= due_ + kMaxCatchUpPeriods * period_) return std::nullopt;
  const auto late = std::chrono::duration_cast<std::chrono::nanoseconds>(now - due_);
  ++overruns_;
  due_ = now;
  return late;
}

}  // namespace pf::sim
