// The test harness's child processes (realtime_stack.hpp): a SIGTERM to the test, as a ctest
// timeout or a Ctrl-C sends it, reaches every child still running, by PID, before the test dies.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "realtime_stack.hpp"

namespace pf::test::rt {
namespace {

// Dead: no such process, or a zombie (the orphan is its new parent's to reap, which in a container
// may never happen).
bool gone(pid_t pid, std::chrono::seconds within) {
  const auto end = Clock::now() + within;
  while (Clock::now() < end) {
    if (::kill(pid, 0) != 0 && errno == ESRCH) return true;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string pid_field, comm, state;
    if (stat >> pid_field >> comm >> state && state == "Z") return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

TEST(ProcessHarness, ASigtermToTheTestReachesItsChildrenByPid) {
  const auto log =
      std::filesystem::temp_directory_path() / ("pf-harness-" + std::to_string(::getpid()) + ".log");
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t test_like = ::fork();
  ASSERT_GE(test_like, 0);
  if (test_like == 0) {
    // A stand-in for a test binary: two children, one already reaped, then it waits for its end.
    ::close(pipe_fds[0]);
    {
      Process done;
      if (!done.spawn({"/bin/true"}, log) || !done.wait(Seconds(10.0))) ::_exit(3);
    }
    Process sleeper;
    if (!sleeper.spawn({"/bin/sleep", "60"}, log)) ::_exit(4);
    const pid_t pid = sleeper.pid();
    if (::write(pipe_fds[1], &pid, sizeof pid) != static_cast<ssize_t>(sizeof pid)) ::_exit(5);
    for (;;) ::pause();
  }
  ::close(pipe_fds[1]);
  pid_t sleeper = -1;
  ASSERT_EQ(::read(pipe_fds[0], &sleeper, sizeof sleeper), static_cast<ssize_t>(sizeof sleeper));
  ::close(pipe_fds[0]);
  ASSERT_GT(sleeper, 0);
  ASSERT_EQ(::kill(test_like, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(test_like, &status, 0), test_like);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM)
      << "the stand-in ended with " << describe_status(status) << ", not by its SIGTERM";
  const bool sleeper_gone = gone(sleeper, std::chrono::seconds(10));
  if (!sleeper_gone) ::kill(sleeper, SIGKILL);  // ours (a grandchild), by PID
  EXPECT_TRUE(sleeper_gone) << "the child " << sleeper << " outlived the SIGTERM to its test";
  std::filesystem::remove(log);
}

}  // namespace
}  // namespace pf::test::rt
