#pragma once
// DDS delivers samples on its own threads; a service whose handlers may block or take long moves
// them onto its main thread through this queue, so its logic is single-threaded and processes
// events in one well-defined order. The lockstep critical path (controller, sim mocap) handles
// them where they arrive instead: see InlineDispatch.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>

#include "dds/stop_signal.hpp"

namespace pf::service {

template <class Event>
class EventQueue {
 public:
  void push(Event e) {
    {
      std::lock_guard lock(mutex_);
      events_.push_back(std::move(e));
    }
    cv_.notify_one();
  }

  // Next event, or nothing after `timeout` or once a stop was requested.
  std::optional<Event> pop(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (events_.empty()) {
      if (dds::StopSignal::requested()) return std::nullopt;
      // Short slices so a signal is noticed promptly even without a notify.
      const auto slice = std::min(deadline, std::chrono::steady_clock::now() + std::chrono::milliseconds(50));
      cv_.wait_until(lock, slice);
      if (std::chrono::steady_clock::now() >= deadline && events_.empty()) return std::nullopt;
    }
    Event e = std::move(events_.front());
    events_.pop_front();
    return e;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Event> events_;
};

}  // namespace pf::service
