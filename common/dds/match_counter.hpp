#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace pf::dds::detail {

// Current matched-peer count of one endpoint, fed by the DDS matched callbacks, so callers can
// block until peers exist instead of sleeping.
class MatchCounter {
public:
    void update(int current);
    int current() const;
    // True once current() >= n; false on timeout or when StopSignal::requested() (checked first).
    bool wait_for(int n, std::chrono::milliseconds timeout) const;

private:
    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;
    int current_ = 0;
};

}  // namespace pf::dds::detail
