#include <fcntl.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dds/participant.hpp"
#include "dds/thread_id_cache.hpp"
#include "dds/topics.hpp"
#include "dds_test_support.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::dds::test {
namespace {

// glibc's gettid() is its own syscall stub, not a call of syscall(), so it is the kernel's
// answer to compare the cache against.
long kernel_tid() { return static_cast<long>(::gettid()); }

TEST(ThreadIdCache, IsTheSyscallSymbolTheProcessBindsTo) {
    EXPECT_TRUE(thread_id_cache_in_effect());
}

TEST(ThreadIdCache, EveryThreadGetsItsOwnKernelId) {
    constexpr int kThreads = 8;
    std::vector<long> cached(kThreads), kernel(kThreads), again(kThreads);
    std::vector<std::thread> threads;
    for (int i = 0; i < kThreads; ++i) {
        threads.emplace_back([&, i] {
            cached[i] = ::syscall(SYS_gettid);
            again[i] = ::syscall(SYS_gettid);
            kernel[i] = kernel_tid();
        });
    }
    for (auto& t : threads) t.join();
    EXPECT_EQ(cached, kernel);
    EXPECT_EQ(again, kernel);
    EXPECT_EQ(std::set<long>(kernel.begin(), kernel.end()).size(), static_cast<std::size_t>(kThreads));
    EXPECT_EQ(::syscall(SYS_gettid), kernel_tid());
}

TEST(ThreadIdCache, ForkedChildAsksTheKernelAgain) {
    const long parent = ::syscall(SYS_gettid);  // primes this thread's cache before the fork
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        const long in_child = ::syscall(SYS_gettid);
        ::_exit(in_child == kernel_tid() && in_child != parent ? 0 : 1);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "the child saw its parent's cached thread id";
}

TEST(ThreadIdCache, OtherSyscallsReachTheKernelWithAllTheirArguments) {
    EXPECT_EQ(::syscall(SYS_getpid), static_cast<long>(::getpid()));

    errno = 0;
    EXPECT_EQ(::syscall(SYS_close, -1), -1);
    EXPECT_EQ(errno, EBADF);

    const int fd = ::memfd_create("pf-thread-id-cache-test", 0);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::write(fd, "abcdef", 6), 6);
    char got[4] = {};
    EXPECT_EQ(::syscall(SYS_pread64, fd, got, 3, 2), 3);
    EXPECT_EQ(std::string(got), "cde");
    ::close(fd);
}

// The point of the cache: Fast DDS's own per-sample assertions land in it.
TEST_F(DdsTest, FastDdsReceivePathAsksTheCache) {
    const auto domain = claim_domain(116);
    Participant sender(domain, "pf-test-tid-sender");
    Participant receiver(domain, "pf-test-tid-receiver");
    Inbox<pf::msg::ImuState> inbox;
    auto writer = sender.make_writer<pf::msg::ImuStatePubSubType>(kImu);
    auto reader = receiver.make_reader<pf::msg::ImuStatePubSubType>(
        kImu, [&](const pf::msg::ImuState& imu) { inbox.push(imu); });
    ASSERT_TRUE(writer.wait_for_matched(1, kGuard));
    ASSERT_TRUE(reader.wait_for_matched(1, kGuard));

    constexpr std::size_t kSamples = 100;
    count_thread_id_cache_answers();
    const auto before = thread_id_cache_answers();
    pf::msg::ImuState imu;
    for (std::size_t i = 0; i < kSamples; ++i) {
        imu.seq(i);
        ASSERT_TRUE(writer.write(imu));
    }
    std::vector<pf::msg::ImuState> got;
    ASSERT_TRUE(inbox.wait_for(kSamples, got));
    EXPECT_GE(thread_id_cache_answers() - before, kSamples)
        << "Fast DDS no longer asks for the thread id per sample; the cache may be unneeded";
}

}  // namespace
}  // namespace pf::dds::test
