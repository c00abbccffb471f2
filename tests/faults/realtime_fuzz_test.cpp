// Malformed datagrams at every UDP port of every service during a realtime hover (issue 12): no
// process dies or hangs, the hover holds, and no log grows per packet. Before the RTPS screen in
// front of Fast DDS (common/dds/rtps_screen.hpp) the same run killed pf-plant, pf-controller and
// pf-mocap with SIGABRT: an assertion in Debian's libfastrtps fires on received bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "realtime_stack.hpp"
#include "scoped_env.hpp"
#include "test_files.hpp"

namespace pf::test {
namespace {

using namespace rt;
using namespace std::chrono_literals;

constexpr int kDomain = 225;
constexpr int kSecureDomain = 232;
constexpr Seconds kStateTimeout{30.0};
constexpr double kHoverLimitM = 0.1;
constexpr uint64_t kDatagrams = 100000;
// Per log, after the whole run: the normal start-up and shutdown lines plus the rate-limited
// warnings (one per 10 s from the screen, at most 20 per 10 s per Fast DDS category).
constexpr std::size_t kLogLineLimit = 300;
// The loggers' and the controller's tolerance of a loaded 2-core machine, as in the fault tests.
constexpr const char* kControllerConfig = "failsafe: {pose_timeout_s: 0.3, imu_timeout_s: 0.3}\n";

std::size_t lines_of(const std::filesystem::path& file) {
  std::ifstream in(file);
  return static_cast<std::size_t>(
      std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n'));
}

// `secure`: a fresh tools/security PKI for the run; every service authenticates and encrypts, and
// this test's observer reads as pf-topic.
void fuzz_hover(const std::string& label, int domain, bool secure) {
  const auto dir = fresh_dir(label);
  write_file(dir / "controller.yaml", kControllerConfig);
  std::optional<ScopedEnv> security;
  if (secure) {
    const auto sec = dir / "sec";
    ASSERT_EQ(run_program({source("tools/security"), "init", sec.string()}, dir / "init.out",
                          dir / "init.err", Seconds(120.0)),
              0)
        << read_file(dir / "init.err");
    security.emplace("PF_DDS_SECURITY", sec.string());
  }
  StackOptions o;
  o.dir = dir;
  o.bin_dir = std::filesystem::path(bin(""));
  o.domain = domain;
  o.controller_config = (dir / "controller.yaml").string();
  o.plant_duration_s = 240.0;
  std::unique_ptr<Observer> observer_owner;
  {
    // Only the observer's participant takes that identity; the services take their own.
    std::optional<ScopedEnv> identity;
    if (secure) identity.emplace("PF_DDS_IDENTITY", "pf-topic");
    observer_owner = std::make_unique<Observer>(domain);
  }
  Observer& observer = *observer_owner;
  RealtimeStack stack(o);
  const auto alive = [&] { return stack.dead().empty(); };
  const auto dead = [&] {
    std::string out;
    for (const auto& d : stack.dead()) out += "\n  " + d;
    return out;
  };

  std::string error;
  ASSERT_TRUE(stack.start_all(&error)) << error;
  std::string arm_out;
  ASSERT_EQ(stack.arm(30.0, &arm_out), 0) << arm_out << dead();
  ASSERT_TRUE(observer.wait_for(
      [](const Snapshot& s) {
        return s.truth && s.truth->position()[2] > 0.9 && s.controller &&
               s.controller->mode() == pf::msg::MODE_FLYING;
      },
      kStateTimeout, alive))
      << "no hover" << dead();
  // Settled at the set-point before the distances count.
  observer.reset_watch(Seconds(2.0));
  observer.wait_for([](const Snapshot&) { return false; }, 2.5s, alive);
  const uint64_t failsafes_before = observer.snapshot().failsafe_statuses;

  std::vector<std::string> argv = {
      bin("pf-fuzz-rtps"), "--count", std::to_string(kDatagrams), "--rate", "20000", "--json"};
  for (Service s : kServices) {
    argv.push_back("--pid");
    argv.push_back(std::to_string(stack.process(s).pid()));
  }
  const int rc = run_program(argv, dir / "fuzz.out", dir / "fuzz.err", Seconds(120.0));
  const auto result = nlohmann::json::parse(read_file(dir / "fuzz.out"), nullptr, false);
  EXPECT_EQ(rc, 0) << read_file(dir / "fuzz.out") << read_file(dir / "fuzz.err") << dead();
  ASSERT_TRUE(result.is_object()) << read_file(dir / "fuzz.err");
  EXPECT_EQ(result["sent"].get<uint64_t>(), kDatagrams) << result.dump();
  // Every service has its discovery and data ports, each of them a target.
  EXPECT_GE(result["ports"].get<uint64_t>(), 2 * kServices.size()) << result.dump();
  EXPECT_TRUE(result["dead"].empty()) << result.dump();

  // A moment more of flight: a receive thread wedged by the flood would show now.
  observer.wait_for([](const Snapshot&) { return false; }, 2s, alive);
  EXPECT_TRUE(alive()) << dead();
  const Snapshot s = observer.snapshot();
  const Watch w = observer.watch();
  EXPECT_EQ(s.failsafe_statuses, failsafes_before) << "FAILSAFE under the flood: " << w.first_failsafe_reason;
  EXPECT_FALSE(w.disarmed_seen);
  ASSERT_GT(w.distances_m.size(), 1000u) << "truth samples kept arriving through the flood";
  EXPECT_LT(percentile95(w.distances_m), kHoverLimitM)
      << "95th percentile of the distance from the set-point under the flood (largest " << w.max_distance_m
      << " m)";

  const auto statuses = stack.stop_all(Seconds(20.0));
  for (Service svc : kServices) {
    const auto it = statuses.find(svc);
    ASSERT_NE(it, statuses.end()) << name(svc);
    EXPECT_TRUE(exited_zero(it->second)) << name(svc) << ": " << describe_status(it->second);
    const auto log = stack.process(svc).log();
    EXPECT_LE(lines_of(log), kLogLineLimit) << log << " grew with the flood";
    EXPECT_NE(read_file(log).find("malformed RTPS datagram"), std::string::npos)
        << log << ": the screen never reported a drop, so the datagrams did not reach " << name(svc);
    if (secure) {
      EXPECT_NE(read_file(log).find("DDS-Security: identity"), std::string::npos)
          << log << " ran without security";
    }
  }
}

TEST(RealtimeFuzz, MalformedDatagramsAtEveryPortDuringAHover) { fuzz_hover("rt-fuzz", kDomain, false); }

// The same with DDS-Security on: what passes the screen meets the security plugins, and the flood
// still kills, wedges and floods the log of nobody.
TEST(RealtimeFuzz, MalformedDatagramsAtEveryPortDuringASecureHover) {
  fuzz_hover("rt-fuzz-secure", kSecureDomain, true);
}

}  // namespace
}  // namespace pf::test
