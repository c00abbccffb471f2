// pf-linkem between two namespaces of a lab this test brings up (tools/labnet up --emulate): UDP
// echoes between the ground station and the vehicle take the delay twice, lose the given share,
// and a change through `labnet netem` applies while the link runs. Sockets only inside the lab.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>

#include "lab_harness.hpp"

namespace pf::test {
namespace {

using Clock = std::chrono::steady_clock;
constexpr uint16_t kEchoPort = 9000;

// This thread moves into `netns` (setns is per thread) and opens a UDP socket bound to `address`.
int socket_in(const std::string& netns, const std::string& address, uint16_t port) {
  const int ns = ::open(("/run/netns/" + netns).c_str(), O_RDONLY | O_CLOEXEC);
  if (ns < 0 || ::setns(ns, CLONE_NEWNET) != 0) return -1;
  ::close(ns);
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(port);
  ::inet_pton(AF_INET, address.c_str(), &at.sin_addr);
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&at), sizeof(at)) != 0) return -1;
  return fd;
}

struct Echoes {
  std::size_t sent = 0, answered = 0;
  std::vector<double> rtt_ms;
  double median_ms() {
    if (rtt_ms.empty()) return -1.0;
    std::nth_element(rtt_ms.begin(), rtt_ms.begin() + rtt_ms.size() / 2, rtt_ms.end());
    return rtt_ms[rtt_ms.size() / 2];
  }
  double min_ms() const { return rtt_ms.empty() ? -1.0 : *std::min_element(rtt_ms.begin(), rtt_ms.end()); }
};

// `count` echoes from the ground station to the vehicle, one at a time, each given `wait`.
Echoes echo(Lab& lab, std::size_t count, std::chrono::milliseconds wait = std::chrono::milliseconds(300)) {
  std::atomic<bool> stop{false};
  std::atomic<int> server_ready{0};
  std::thread server([&] {
    const int fd = socket_in(lab.netns("vehicle"), lab.addr("vehicle"), kEchoPort);
    server_ready = fd >= 0 ? 1 : -1;
    if (fd < 0) return;
    char buf[64];
    while (!stop) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      sockaddr_in from{};
      socklen_t len = sizeof(from);
      const ssize_t n = ::recvfrom(fd, buf, sizeof(buf), 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n > 0) ::sendto(fd, buf, static_cast<std::size_t>(n), 0, reinterpret_cast<sockaddr*>(&from), len);
    }
    ::close(fd);
  });
  while (server_ready == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  Echoes e;
  std::thread client([&] {
    const int fd = socket_in(lab.netns("ground"), lab.addr("ground"), 0);
    if (fd < 0 || server_ready < 0) return;
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(kEchoPort);
    ::inet_pton(AF_INET, lab.addr("vehicle").c_str(), &to.sin_addr);
    for (uint32_t seq = 0; seq < count; ++seq) {
      const auto sent = Clock::now();
      ::sendto(fd, &seq, sizeof(seq), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to));
      ++e.sent;
      const auto deadline = sent + wait;
      while (Clock::now() < deadline) {
        pollfd p{fd, POLLIN, 0};
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
        if (::poll(&p, 1, static_cast<int>(left.count()) + 1) <= 0) continue;
        uint32_t back = 0;
        if (::recv(fd, &back, sizeof(back), 0) == sizeof(back) && back == seq) {
          ++e.answered;
          e.rtt_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - sent).count());
          break;
        }
      }
    }
    ::close(fd);
  });
  client.join();
  stop = true;
  server.join();
  return e;
}

TEST(LinkEmulator, EchoesTakeTheDelayTwiceLoseTheirShareAndFollowAChange) {
  if (::geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
  Lab lab("e");
  std::string out;
  ASSERT_TRUE(lab.up(&out, "vehicle")) << out;

  Echoes plain = echo(lab, 50);
  ASSERT_EQ(plain.answered, plain.sent) << "an unimpaired emulated link lost echoes";
  const double plain_ms = plain.median_ms();

  ASSERT_TRUE(lab.netem("vehicle", 5.0, 0.0, 0.0, &out)) << out;
  EXPECT_NE(out.find("delay 5 ms"), std::string::npos) << out;
  Echoes delayed = echo(lab, 50);
  ASSERT_EQ(delayed.answered, delayed.sent);
  // Never faster than the delay there and back; the rest is scheduling, bounded for a loaded host.
  EXPECT_GE(delayed.min_ms(), 10.0);
  EXPECT_LT(delayed.median_ms(), 10.0 + plain_ms + 20.0);

  // 20 % each way: an echo comes back with probability 0.8 * 0.8 = 0.64.
  ASSERT_TRUE(lab.netem("vehicle", 0.0, 0.0, 20.0, &out)) << out;
  Echoes lossy = echo(lab, 300, std::chrono::milliseconds(100));
  const double share = static_cast<double>(lossy.answered) / static_cast<double>(lossy.sent);
  EXPECT_GT(share, 0.53);  // 0.64 +- 4 binomial sd (0.028)
  EXPECT_LT(share, 0.75);

  const std::string counts = lab.down();
  EXPECT_NE(counts.find("labnet: vehicle link"), std::string::npos) << counts;
  EXPECT_NE(counts.find("\"lost\""), std::string::npos) << counts;
  std::cout << "echo round trip through pf-linkem: median " << plain_ms << " ms unimpaired, "
            << delayed.median_ms() << " ms at 5 ms each way; " << lossy.answered << " of " << lossy.sent
            << " echoes back at 20 % loss each way\n";
}

TEST(LinkEmulator, ABadSettingIsRefusedAndTheLinkStaysAsItWas) {
  if (::geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
  Lab lab("f");
  std::string out;
  ASSERT_TRUE(lab.up(&out, "vehicle")) << out;
  ASSERT_TRUE(lab.netem("vehicle", 3.0, 0.0, 0.0, &out)) << out;
  // labnet checks numbers itself; the emulator's own check guards a hand-edited settings file.
  write_file("/run/pf-labnet/" + lab.name() + "/vehicle.impair", "3 banana\n");
  const std::string pidfile = read_file("/run/pf-labnet/" + lab.name() + "/vehicle.pid");
  ASSERT_EQ(::kill(static_cast<pid_t>(std::stol(pidfile)), SIGHUP), 0);
  std::string log;
  for (int i = 0; i < 100 && log.find("banana") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    log = read_file("/run/pf-labnet/" + lab.name() + "/vehicle.log");
  }
  EXPECT_NE(log.find("jitter 'banana': expected a number from 0 to 10000; the link stays delay 3 ms"),
            std::string::npos)
      << log;
  Echoes e = echo(lab, 20);
  EXPECT_EQ(e.answered, e.sent);
  EXPECT_GE(e.min_ms(), 6.0);
  EXPECT_FALSE(lab.netem("vehicle", -1.0, 0.0, 0.0, &out));
  EXPECT_NE(out.find("not a non-negative number"), std::string::npos) << out;
  EXPECT_FALSE(lab.netem("nohost", 1.0, 0.0, 0.0, &out));
  EXPECT_NE(out.find("no host 'nohost'"), std::string::npos) << out;
}

TEST(LinkEmulator, UpFailsCleanlyForAnUnknownEmulatedHost) {
  if (::geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
  Lab lab("g");
  std::string out;
  EXPECT_FALSE(lab.up(&out, "plane"));
  EXPECT_NE(out.find("--emulate 'plane': not one of the hosts"), std::string::npos) << out;
  const auto rc = rt::run_program({"/bin/sh", "-c", "ip netns list | grep -c pf-" + lab.name() + "- || true"},
                                  "/tmp/labnet-g.out", "/tmp/labnet-g.err", rt::Seconds(10.0));
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(read_file("/tmp/labnet-g.out"), "0\n") << "a failed up left namespaces behind";
}

}  // namespace
}  // namespace pf::test
