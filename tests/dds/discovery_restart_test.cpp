// A restarted discovery server's wait (discovery_restart.hpp): how long, from the previous
// instance's alive marker, and the marker itself on disk. Also that a server's QoS announces the
// short lease the wait is computed from.
#include "dds/discovery_restart.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>

#include "dds/network_setup.hpp"

namespace pf::dds {
namespace {

using std::chrono::milliseconds;

TEST(DiscoveryRestart, AServerWithNoPredecessorOrAnOldOneStartsAtOnce) {
  EXPECT_EQ(discovery_restart_wait(std::nullopt), milliseconds{0});
  EXPECT_EQ(discovery_restart_wait(kDiscoveryServerLease + kDiscoveryRestartMargin), milliseconds{0});
  EXPECT_EQ(discovery_restart_wait(milliseconds{3'600'000}), milliseconds{0});
}

TEST(DiscoveryRestart, ARecentPredecessorIsWaitedOutPastItsLease) {
  EXPECT_EQ(discovery_restart_wait(milliseconds{0}), kDiscoveryServerLease + kDiscoveryRestartMargin);
  EXPECT_EQ(discovery_restart_wait(milliseconds{600}),
            kDiscoveryServerLease + kDiscoveryRestartMargin - milliseconds{600});
  EXPECT_EQ(discovery_restart_wait(milliseconds{700}, milliseconds{1000}, milliseconds{100}),
            milliseconds{400});
  // A marker from the future (the clock was set back) counts as just touched.
  EXPECT_EQ(discovery_restart_wait(milliseconds{-5000}), kDiscoveryServerLease + kDiscoveryRestartMargin);
  // The margin covers the marker's touch period: the wait outlasts the lease even when the
  // predecessor died just before its next touch.
  EXPECT_GT(kDiscoveryRestartMargin, kDiscoveryAlivePeriod);
}

class DiscoveryAliveMarkerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("pf-alive-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(DiscoveryAliveMarkerTest, IsAbsentUntilTouchedThenAgesFromTheLastTouch) {
  const DiscoveryAliveMarker marker(dir_, 1);
  EXPECT_EQ(marker.path(), dir_ / "server-1.alive");
  EXPECT_FALSE(marker.age());
  marker.touch();
  ASSERT_TRUE(marker.age());
  EXPECT_LT(*marker.age(), milliseconds{1000});
  // Backdate it by a minute: the age follows the modification time.
  struct timespec times[2] = {{0, UTIME_OMIT}, {::time(nullptr) - 60, 0}};
  ASSERT_EQ(::utimensat(AT_FDCWD, marker.path().c_str(), times, 0), 0);
  ASSERT_TRUE(marker.age());
  EXPECT_NEAR(static_cast<double>(marker.age()->count()), 60'000.0, 1500.0);
  EXPECT_EQ(discovery_restart_wait(marker.age()), milliseconds{0});
  marker.touch();
  EXPECT_LT(*marker.age(), milliseconds{1000});
  EXPECT_GT(discovery_restart_wait(marker.age()), kDiscoveryServerLease);
}

TEST_F(DiscoveryAliveMarkerTest, AnUnwritableDirectoryIsNamedInTheError) {
  const DiscoveryAliveMarker marker(dir_ / "missing", 0);
  try {
    marker.touch();
    FAIL() << "touched a marker in a directory that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((dir_ / "missing" / "server-0.alive").string()), std::string::npos)
        << e.what();
  }
}

TEST(DiscoveryRestart, AServerAnnouncesTheLeaseTheWaitIsBuiltOn) {
  const auto setup = parse_network_setup("lab", "10.77.0.2", "10.77.0.2:11811,10.77.0.1:11811");
  eprosima::fastdds::dds::DomainParticipantQos qos;
  apply_discovery_server_role(setup, 0, qos);
  const auto& discovery = qos.wire_protocol().builtin.discovery_config;
  EXPECT_DOUBLE_EQ(discovery.leaseDuration.to_ns() / 1e6, static_cast<double>(kDiscoveryServerLease.count()));
  EXPECT_DOUBLE_EQ(discovery.leaseDuration_announcementperiod.to_ns() / 1e6,
                   static_cast<double>(kDiscoveryServerAnnouncement.count()));
  // Several announcements fit in a lease, so one lost datagram does not time the server out.
  EXPECT_GE(kDiscoveryServerLease / kDiscoveryServerAnnouncement, 4);
}

}  // namespace
}  // namespace pf::dds
