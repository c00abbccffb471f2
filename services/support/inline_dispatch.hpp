#pragma once
// Runs a service's sample handlers on the DDS thread that delivered the sample, one at a time.
// Handing each sample to the service's own thread (EventQueue) costs a wake-up and a context
// switch per sample. On this 2-core VM those futex round trips were most of a lockstep step:
// perf counted 14 futex calls per lab step in pf-controller, 7 context switches, and the
// controller's answer to the IMU sample waited for its own thread to be scheduled. The service's
// main thread only waits for the end and runs what falls due on wall time (the realtime watchdog).
//
// A handler must not write a sample that this same participant reads: Fast DDS delivers it to
// the local reader on the writing thread while that reader's own lock may be held by a second
// DDS thread waiting here (lock order inversion). Such writes go out after run() returns.
#include <chrono>
#include <condition_variable>
#include <mutex>

namespace pf::service {

class InlineDispatch {
 public:
  // Runs f with every other handler excluded; nothing runs once finish() was called.
  template <class F>
  void run(F&& f) {
    std::lock_guard lock(mutex_);
    if (!finished_) f();
  }

  // From inside run(): the service is done (a lockstep END); run() calls nothing from now on.
  void finish() {
    finished_ = true;
    cv_.notify_all();
  }

  // From outside run(): once it returns no handler runs any more, so the owner's state can go
  // while DDS threads still deliver (call it first in the owner's destructor).
  void close() {
    std::lock_guard lock(mutex_);
    finish();
  }

  // Waits for finish() or for stop_requested() to turn true (looked at every 50 ms): a service's
  // main thread while its handlers run on the DDS threads.
  template <class StopRequested>
  void wait_until_finished(StopRequested&& stop_requested) {
    while (!stop_requested() && !wait_finished(std::chrono::milliseconds(50))) {
    }
  }

  // Waits up to `timeout` for finish(); true once finished.
  bool wait_finished(std::chrono::steady_clock::duration timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return finished_; });
    return finished_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool finished_ = false;
};

}  // namespace pf::service
