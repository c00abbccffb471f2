#include "dds/rtps_screen.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <thread>
#include <vector>

#include "dds/log_rate_limit.hpp"
#include "dds/participant.hpp"
#include "dds/screened_transport.hpp"
#include "dds_test_support.hpp"
#include "rtps_mutator.hpp"

namespace pf::dds::test {
namespace {

using Bytes = std::vector<uint8_t>;

Bytes header() {
  Bytes m = {'R', 'T', 'P', 'S', 2, 3, 0x01, 0x0f};
  m.resize(20, 0xab);
  return m;
}

// A little-endian submessage with `body` bytes of payload and a declared length of `declared`.
void add(Bytes& m, uint8_t id, std::size_t body, std::size_t declared) {
  m.push_back(id);
  m.push_back(0x01);
  m.push_back(static_cast<uint8_t>(declared & 0xff));
  m.push_back(static_cast<uint8_t>(declared >> 8));
  m.insert(m.end(), body, 0);
}
void add(Bytes& m, uint8_t id, std::size_t body) { add(m, id, body, body); }

RtpsScreenResult screen(const Bytes& m) { return screen_rtps(m.data(), m.size()); }

// Fast DDS 2.9's walk over a message (MessageReceiver::processCDRMsg / readSubmessageHeader),
// written from the RTPS spec: true if every submessage header it would read is whole and no
// length points past the end, and no statistics submessage is left in it.
bool walks_cleanly(const uint8_t* data, std::size_t size) {
  std::size_t pos = 20;
  while (pos < size) {
    if (size - pos < 4) return false;
    const uint8_t id = data[pos];
    const bool le = (data[pos + 1] & 1) != 0;
    std::size_t length = le ? (data[pos + 2] | (data[pos + 3] << 8)) : ((data[pos + 2] << 8) | data[pos + 3]);
    pos += 4;
    if (pos + length > size) return false;
    if (id == kStatisticsSubmessageId) return false;
    if (length == 0 && id != 0x01 && id != 0x09) return true;
    pos += (length + 3) & ~std::size_t{3};
  }
  return true;
}

TEST(RtpsScreen, AWellFormedMessageIsForwardedWhole) {
  auto m = header();
  add(m, 0x09, 8);   // INFO_TS
  add(m, 0x15, 40);  // DATA
  const auto r = screen(m);
  EXPECT_EQ(r.forward_size, m.size());
  EXPECT_EQ(r.reason, nullptr);
  EXPECT_FALSE(r.statistics_cut);
}

TEST(RtpsScreen, TheStatisticsSubmessageIsCutOffWhateverItsLength) {
  for (const std::size_t declared : {56u, 4u, 0u}) {
    auto m = header();
    add(m, 0x09, 8);
    const std::size_t at = m.size();
    add(m, kStatisticsSubmessageId, 56, declared);
    const auto r = screen(m);
    EXPECT_EQ(r.forward_size, at) << "declared " << declared;
    EXPECT_TRUE(r.statistics_cut);
  }
  auto alone = header();
  add(alone, kStatisticsSubmessageId, 4);
  EXPECT_EQ(screen(alone).forward_size, 0u) << "nothing left to forward";
}

TEST(RtpsScreen, StructuralDamageDropsTheDatagramAndSaysWhy) {
  EXPECT_STREQ(screen(Bytes(12, 0)).reason, "shorter than an RTPS header");
  auto not_rtps = header();
  not_rtps[0] = 'X';
  add(not_rtps, 0x09, 8);
  EXPECT_STREQ(screen(not_rtps).reason, "no RTPS magic");
  auto v3 = header();
  v3[4] = 3;
  add(v3, 0x09, 8);
  EXPECT_STREQ(screen(v3).reason, "not RTPS version 2");
  EXPECT_STREQ(screen(header()).reason, "no submessage");
  auto lying = header();
  add(lying, 0x15, 16, 400);
  EXPECT_STREQ(screen(lying).reason, "a submessage longer than the datagram");
  auto torn = header();
  add(torn, 0x09, 8);
  torn.push_back(0x15);
  torn.push_back(0x01);
  EXPECT_STREQ(screen(torn).reason, "a truncated submessage header");
  for (const char* reason : {screen(lying).reason, screen(torn).reason}) EXPECT_NE(reason, nullptr);
  EXPECT_EQ(screen(torn).forward_size, 0u);
}

TEST(RtpsScreen, LengthsFollowTheFourByteAlignmentAndTheLastSubmessageRule) {
  // A 5-byte body: the next header is at the next multiple of 4, as Fast DDS reads it.
  auto aligned = header();
  add(aligned, 0x0e, 5);
  aligned.insert(aligned.end(), 3, 0);
  add(aligned, 0x09, 8);
  EXPECT_EQ(screen(aligned).forward_size, aligned.size());
  // Length 0 on DATA: "up to the end", whatever follows.
  auto last = header();
  add(last, 0x15, 30, 0);
  EXPECT_EQ(screen(last).forward_size, last.size());
  // Length 0 on PAD and INFO_TS means empty, so a following header must be whole.
  auto pad = header();
  add(pad, 0x01, 0);
  pad.push_back(0x09);
  EXPECT_EQ(screen(pad).forward_size, 0u);
}

TEST(RtpsScreen, WhatItForwardsOfTheFuzzersDatagramsFastDdsWalksCleanly) {
  pf::fuzz::RtpsMutator mutator(7);
  std::size_t forwarded = 0, cut = 0;
  for (int i = 0; i < 50000; ++i) {
    const auto d = mutator.next();
    const auto r = screen_rtps(d.data(), d.size());
    if (r.forward_size == 0) continue;
    ++forwarded;
    cut += r.statistics_cut ? 1 : 0;
    ASSERT_TRUE(walks_cleanly(d.data(), r.forward_size))
        << "datagram " << i << " of " << d.size() << " bytes";
  }
  // Not a vacuous pass: a good share of the mutations is well-formed enough to reach Fast DDS.
  EXPECT_GT(forwarded, 5000u);
  EXPECT_GT(cut, 300u);
}

TEST(LogRateLimiter, LetsABurstThroughPerWindowAndCountsTheRest) {
  using namespace std::chrono_literals;
  LogRateLimiter limiter(3, 10s);
  const auto t0 = LogRateLimiter::Clock::time_point{} + 1h;
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(limiter.admit("a", t0).log);
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(limiter.admit("a", t0 + 1s).log);
  EXPECT_TRUE(limiter.admit("b", t0 + 1s).log) << "another key has its own budget";
  const auto next = limiter.admit("a", t0 + 10s);
  EXPECT_TRUE(next.log);
  EXPECT_EQ(next.suppressed_before, 100u);
  EXPECT_EQ(limiter.admit("a", t0 + 10s).suppressed_before, 0u);
}

class RtpsScreenLive : public DdsTest {};

// Debian's libfastrtps aborts on this datagram (assert in RTPSStatisticsMessages.hpp) when it
// reaches the parser: if the screen were not in front of it, this test process would die.
TEST_F(RtpsScreenLive, AShortStatisticsSubmessageAndGarbageDoNotKillAParticipant) {
  const auto domain = claim_domain(129);
  Participant participant(domain, "pf-test-rtps-screen");
  std::vector<uint16_t> ports;
  for (const auto& locator : participant.announced_locators()) {
    if (locator.rfind("UDPv4:127.0.0.1:", 0) == 0)
      ports.push_back(static_cast<uint16_t>(std::stoi(locator.substr(16))));
  }
  ASSERT_FALSE(ports.empty());

  const int sock = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in self{};
  self.sin_family = AF_INET;
  self.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(sock, reinterpret_cast<sockaddr*>(&self), sizeof(self)), 0);
  auto short_statistics = header();
  add(short_statistics, 0x09, 8);
  add(short_statistics, kStatisticsSubmessageId, 4);
  auto garbage = header();
  add(garbage, 0x15, 16, 900);

  const auto before = screen_counts();
  for (const uint16_t port : ports) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    to.sin_port = htons(port);
    for (const Bytes* d : {&short_statistics, &garbage}) {
      ASSERT_EQ(::sendto(sock, d->data(), d->size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to)),
                static_cast<ssize_t>(d->size()));
    }
    // And what pf-fuzz-rtps sends, which killed pf-plant before the screen existed.
    pf::fuzz::RtpsMutator mutator(port);
    for (int i = 0; i < 2000; ++i) {
      const auto d = mutator.next();
      ::sendto(sock, d.data(), d.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to));
      if (i % 200 == 0)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));  // within the socket buffer
    }
  }
  ::close(sock);
  const auto deadline = std::chrono::steady_clock::now() + kGuard;
  while (screen_counts().dropped < before.dropped + ports.size() &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const auto after = screen_counts();
  EXPECT_GE(after.dropped - before.dropped, ports.size()) << "one garbage datagram per port";
  EXPECT_GE(after.statistics_cut - before.statistics_cut, ports.size())
      << "one short statistics submessage per port";
}

}  // namespace
}  // namespace pf::dds::test
