// Interposes libc's syscall(): see thread_id_cache.hpp for why. Written with care for what may
// call it: libstdc++ and glibc reach syscall() for futex waits, so nothing here may block, lock,
// allocate or use a guarded static — only atomics, constant-initialised thread_locals and dlsym.
#include "dds/thread_id_cache.hpp"

#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdarg>

namespace {

using SyscallFn = long (*)(long, ...);

std::atomic<SyscallFn> libc_syscall{nullptr};

SyscallFn real_syscall() {
    SyscallFn fn = libc_syscall.load(std::memory_order_acquire);
    if (fn == nullptr) {
        // Racing first callers all get the same answer; storing it twice is harmless.
        fn = reinterpret_cast<SyscallFn>(dlsym(RTLD_NEXT, "syscall"));
        libc_syscall.store(fn, std::memory_order_release);
    }
    return fn;
}

// A forked child is a new thread with a new id but inherits the parent's thread_locals: the
// generation moves on in the child so that its first gettid asks the kernel again.
std::atomic<unsigned> fork_generation{1};

struct CachedId {
    unsigned generation;
    long tid;
};
constinit thread_local CachedId cached_id{0, 0};
// Counted only while a test asks: a shared counter bumped 4-5 times per received sample would
// bounce its cache line between the receive threads for nothing.
std::atomic<bool> counting{false};
std::atomic<unsigned long long> answers{0};

long cached_thread_id() {
    if (counting.load(std::memory_order_relaxed)) answers.fetch_add(1, std::memory_order_relaxed);
    const unsigned generation = fork_generation.load(std::memory_order_relaxed);
    if (cached_id.generation != generation) {
        cached_id.tid = real_syscall()(SYS_gettid);
        cached_id.generation = generation;
    }
    return cached_id.tid;
}

const bool fork_handler_registered = [] {
    return pthread_atfork(nullptr, nullptr,
                          [] { fork_generation.fetch_add(1, std::memory_order_relaxed); }) == 0;
}();

}  // namespace

// Same contract as glibc's: up to six register-sized arguments, the result or -1 with errno set
// (by libc's own syscall(), which the non-gettid path returns untouched). Reading six va_args
// whatever the caller passed is what a syscall wrapper does on every ABI Linux runs on.
extern "C" long syscall(long number, ...) noexcept {
    if (number == SYS_gettid) return cached_thread_id();
    va_list args;
    va_start(args, number);
    long a[6];
    for (long& arg : a) arg = va_arg(args, long);
    va_end(args);
    return real_syscall()(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}

namespace pf::dds {

bool thread_id_cache_in_effect() {
    return fork_handler_registered &&
           dlsym(RTLD_DEFAULT, "syscall") == reinterpret_cast<void*>(&::syscall);
}

void count_thread_id_cache_answers() { counting.store(true, std::memory_order_relaxed); }

unsigned long long thread_id_cache_answers() { return answers.load(std::memory_order_relaxed); }

}  // namespace pf::dds
