#pragma once
// A recorder needs every sample, not each one the moment it arrives. A DDS receive thread that
// waits for its next sample costs whoever writes it a wake-up (two futex calls on Fast DDS's
// shared-memory port; on a paravirtualised VM each one a trip to the hypervisor) and costs the
// recorder a context switch, on the control loop's CPUs. So a receive thread that was idle first
// sleeps one batch period: meanwhile the samples queue up in its port without waking anybody,
// and it then takes them back to back. It never sleeps while it drains a queue (the next sample
// follows the last one within idle_gap), and after a sleep it stays awake at least a quarter of a
// period, so it is awake at least a fifth of the time and a burst cannot outrun it.
#include <chrono>

namespace pf::logger {

class WakeBatcher {
 public:
  using Clock = std::chrono::steady_clock;
  struct ThreadState {
    Clock::time_point last_end{};        // the last sample handled on this thread
    Clock::time_point last_sleep_end{};  // the end of its last batch sleep
  };

  // period 0: never sleep.
  explicit WakeBatcher(Clock::duration period, Clock::duration idle_gap = std::chrono::microseconds(50))
      : period_(period), idle_gap_(idle_gap) {}

  // How long the thread should sleep before handling the sample it holds at `now`.
  Clock::duration sleep_before(const ThreadState& thread, Clock::time_point now) const {
    if (period_ <= Clock::duration::zero()) return Clock::duration::zero();
    if (now - thread.last_end < idle_gap_) return Clock::duration::zero();          // draining a queue
    if (now - thread.last_sleep_end < period_ / 4) return Clock::duration::zero();  // just slept
    return period_;
  }

  Clock::duration period() const { return period_; }

 private:
  Clock::duration period_;
  Clock::duration idle_gap_;
};

}  // namespace pf::logger
