// The network rule, checked on the wire: while the five services run, every SPDP announcement
// any of them sends lists only 127.0.0.1 or shared-memory locators, and no multicast locator.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <map>

#include "dds/spdp_capture.hpp"
#include "stack_harness.hpp"

using namespace pf::test;
using eprosima::fastrtps::rtps::Locator_t;

namespace {

constexpr int kDomain = 127;

// A discovery port of participant id 31..0 that nobody holds: the services' initial peers
// (127.0.0.1, ids 0..31) announce to it.
int bind_free_spdp_port() {
  for (int id = 31; id >= 0; --id) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(7400 + 250 * kDomain + 10 + 2 * id));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
      timeval tv{0, 200000};
      setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
      return fd;
    }
    ::close(fd);
  }
  return -1;
}

bool loopback_or_shm(const Locator_t& l) {
  if (l.kind == LOCATOR_KIND_SHM) return true;
  return l.kind == LOCATOR_KIND_UDPv4 && l.address[12] == 127 && l.address[13] == 0 && l.address[14] == 0 && l.address[15] == 1;
}

}  // namespace

TEST(StackNetwork, EveryServiceAnnouncesOnlyLoopbackOrSharedMemory) {
  const auto dir = fresh_dir("locators");
  const int fd = bind_free_spdp_port();
  ASSERT_GE(fd, 0) << "no free SPDP port on domain " << kDomain;

  const std::string launcher = bin("pf-launch");
  std::vector<std::string> args = {launcher, source("services/launch/realtime_hover.yaml"), "--root", source_root(),
                                   "--run-dir", (dir / "run").string(), "--domain", std::to_string(kDomain),
                                   "--var", "duration=120"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, (dir / "launch.out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, launcher.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);

  std::map<pf::dds::detail::GuidPrefix, pf::dds::detail::SpdpLocators> seen;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::vector<uint8_t> buf(65536);
  while (seen.size() < 5 && std::chrono::steady_clock::now() < deadline) {
    const ssize_t n = ::recv(fd, buf.data(), buf.size(), 0);
    if (n < 20) continue;
    pf::dds::detail::GuidPrefix prefix{};
    std::copy(buf.begin() + 8, buf.begin() + 20, prefix.begin());  // RTPS header: "RTPS", version, vendor, prefix
    if (auto locators = pf::dds::detail::parse_spdp_locators(buf.data(), static_cast<size_t>(n), prefix)) seen[prefix] = *locators;
  }
  ::close(fd);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);

  ASSERT_GE(seen.size(), 5u) << "announcements from fewer than the 5 services";
  for (const auto& [prefix, l] : seen) {
    EXPECT_TRUE(l.metatraffic_multicast.empty());
    EXPECT_TRUE(l.default_multicast.empty());
    EXPECT_FALSE(l.metatraffic_unicast.empty());
    for (const auto* list : {&l.metatraffic_unicast, &l.default_unicast}) {
      for (const auto& loc : *list) EXPECT_TRUE(loopback_or_shm(loc)) << "kind " << loc.kind << " port " << loc.port;
    }
  }
}
