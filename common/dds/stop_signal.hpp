#pragma once

#include <chrono>
#include <cstdint>
#include <functional>

namespace pf::dds {

// Process-wide, one-way stop request: set by SIGINT/SIGTERM (once install() ran) or by
// request(); never cleared. Blocking waits of the DDS layer (wait_for_matched) return early on it.
class StopSignal {
public:
    // Constructing one is the same as install(); kept so `StopSignal stop;` reads naturally.
    StopSignal() { install(); }

    // Installs SIGINT/SIGTERM handlers (idempotent). The handler is reset after the first
    // delivery, so a second Ctrl-C kills a process that hangs while shutting down.
    static void install();
    static bool requested() noexcept;
    // Same effect as a signal, from normal (non-handler) code.
    static void request() noexcept;
    // Sleeps up to `timeout`; returns true as soon as a stop is (or already was) requested.
    static bool wait_for(std::chrono::nanoseconds timeout);

    // While alive, `wake` is called (from an arbitrary thread) when a stop is requested, so
    // condition-variable waits can be woken. `wake` must not block and must not throw.
    class WakeGuard {
    public:
        explicit WakeGuard(std::function<void()> wake);
        ~WakeGuard();
        WakeGuard(const WakeGuard&) = delete;
        WakeGuard& operator=(const WakeGuard&) = delete;

    private:
        std::uint64_t id_;
    };
};

}  // namespace pf::dds
