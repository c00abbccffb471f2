#pragma once
// The timing rule of a realtime loop, shared by pf-plant and pf-bench-jitter so that the
// benchmark's missed periods are the floor under the vehicle's: period k+1 is due one period
// after period k was due (no drift from the work done in between), and a loop more than ten
// periods behind starts again from now instead of catching up in a burst, which would hand a
// vehicle a flood of stale steps. Pure arithmetic on time points: the caller waits.
#include <chrono>
#include <cstdint>
#include <optional>

namespace pf::sim {

class PeriodicSchedule {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr int64_t kMaxCatchUpPeriods = 10;

  PeriodicSchedule(std::chrono::nanoseconds period, Clock::time_point first_due)
      : period_(period.count() > 0 ? period : std::chrono::nanoseconds(1)), due_(first_due) {}

  // When the current period is due: what to wait for.
  Clock::time_point due() const { return due_; }

  // The current period is done at `now`: the next one becomes current. Returns how far `now` is
  // past the next period when it is more than kMaxCatchUpPeriods behind; the next period is then
  // due at `now`.
  std::optional<std::chrono::nanoseconds> advance(Clock::time_point now);

  uint64_t overruns() const { return overruns_; }

 private:
  std::chrono::nanoseconds period_;
  Clock::time_point due_;
  uint64_t overruns_ = 0;
};

}  // namespace pf::sim
