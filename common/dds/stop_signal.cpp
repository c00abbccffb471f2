#include "dds/stop_signal.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <map>
#include <mutex>
#include <thread>

#include <fcntl.h>
#include <poll.h>
#include <time.h>
#include <unistd.h>

namespace pf::dds {
namespace {

std::atomic<bool> g_stop{false};
// Self-pipe: a byte is written on stop and never read, so the read end stays readable forever
// and any number of waiters can poll it.
std::atomic<int> g_pipe_read{-1};
std::atomic<int> g_pipe_write{-1};

static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "signal handler needs lock-free atomics");

void open_pipe_once() {
    static std::once_flag once;
    std::call_once(once, [] {
        int fds[2];
        if (::pipe2(fds, O_CLOEXEC | O_NONBLOCK) == 0) {
            g_pipe_read.store(fds[0]);
            g_pipe_write.store(fds[1]);
        }
    });
}

void mark_stop() noexcept {
    g_stop.store(true);
    const int fd = g_pipe_write.load();
    if (fd >= 0) {
        const char byte = 1;
        // A full pipe is already readable, so a failed write loses nothing.
        [[maybe_unused]] const ssize_t n = ::write(fd, &byte, 1);
    }
}

extern "C" void on_stop_signal(int) {
    const int saved_errno = errno;
    mark_stop();
    errno = saved_errno;
}

struct WakerRegistry {
    std::mutex mutex;
    std::uint64_t next_id = 0;
    std::map<std::uint64_t, std::function<void()>> wakers;
};

WakerRegistry& registry() {
    static auto* instance = new WakerRegistry;  // leaked: the watcher may use it during exit
    return *instance;
}

void wake_all() noexcept {
    auto& reg = registry();
    std::lock_guard<std::mutex> lock(reg.mutex);
    for (auto& [id, wake] : reg.wakers) wake();
}

// Signal handlers cannot notify condition variables, so this thread turns the pipe byte into
// wake-ups.
void watch_pipe() {
    const int fd = g_pipe_read.load();
    pollfd pfd{fd, POLLIN, 0};
    while (!g_stop.load()) {
        if (::poll(&pfd, 1, -1) < 0 && errno != EINTR) return;
    }
    wake_all();
}

}  // namespace

void StopSignal::install() {
    open_pipe_once();
    static std::once_flag once;
    std::call_once(once, [] {
        struct sigaction action {};
        action.sa_handler = on_stop_signal;
        sigemptyset(&action.sa_mask);
        action.sa_flags = SA_RESETHAND | SA_RESTART;
        ::sigaction(SIGINT, &action, nullptr);
        ::sigaction(SIGTERM, &action, nullptr);
        if (g_pipe_read.load() >= 0) std::thread(watch_pipe).detach();
    });
}

bool StopSignal::requested() noexcept { return g_stop.load(); }

void StopSignal::request() noexcept {
    open_pipe_once();
    mark_stop();
    wake_all();
}

bool StopSignal::wait_for(std::chrono::nanoseconds timeout) {
    open_pipe_once();
    const int fd = g_pipe_read.load();
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!g_stop.load()) {
        const auto left = deadline - std::chrono::steady_clock::now();
        if (left <= std::chrono::nanoseconds::zero()) return false;
        const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
        timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
        pollfd pfd{fd, POLLIN, 0};
        // EINTR (e.g. our own signal) just re-checks the flag.
        if (::ppoll(&pfd, 1, &ts, nullptr) < 0 && errno != EINTR) return g_stop.load();
    }
    return true;
}

StopSignal::WakeGuard::WakeGuard(std::function<void()> wake) {
    auto& reg = registry();
    std::lock_guard<std::mutex> lock(reg.mutex);
    id_ = reg.next_id++;
    reg.wakers.emplace(id_, std::move(wake));
}

StopSignal::WakeGuard::~WakeGuard() {
    auto& reg = registry();
    std::lock_guard<std::mutex> lock(reg.mutex);
    reg.wakers.erase(id_);
}

}  // namespace pf::dds
