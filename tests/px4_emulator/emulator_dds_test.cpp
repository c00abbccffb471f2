// pf-px4-emulator as a process, driven over DDS (domain 231, loopback) the way a bridge drives
// PX4: heartbeat + thrust, DO_SET_MODE OFFBOARD, ARM, then the heartbeat stops.
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "dds/participant.hpp"
#include "px4_emulator/commander.hpp"
#include "px4_emulator/px4_codec.hpp"
#include "realtime_stack.hpp"

using namespace pf::px4emu;
using namespace std::chrono_literals;

namespace {

constexpr std::uint32_t kDomain = 231;

std::uint64_t realtime_us() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000ull + static_cast<std::uint64_t>(ts.tv_nsec) / 1000;
}

struct LastStatus {
  std::mutex mutex;
  std::optional<VehicleStatus> status;
  std::vector<VehicleCommandAck> acks;
  std::uint64_t status_count = 0, odometry_count = 0, bad_size = 0;
};

}  // namespace

TEST(Px4EmulatorProcess, OffboardArmFlyAndHeartbeatLoss) {
  const std::string report = ::testing::TempDir() + "px4_emulator_dds_test.json";
  std::remove(report.c_str());
  pf::test::rt::Process emulator;
  ASSERT_TRUE(emulator.spawn({PF_PX4_EMULATOR_BIN, "--domain", std::to_string(kDomain), "--report", report,
                              "--duration", "30", "--log-level", "info"},
                             ::testing::TempDir() + "px4_emulator_dds_test.log"));

  pf::dds::Participant p(kDomain, "px4-emulator-test");
  const Release r = Release::V1_15;
  auto writer = [&](const std::string& name, const std::string& type, std::size_t size) {
    return p.make_opaque_writer(topic_name("", "in", name), type_name(type), static_cast<std::uint32_t>(size),
                                "px4:fmu-in");
  };
  auto ocm = writer("offboard_control_mode", "OffboardControlMode", 64);
  auto thrust = writer("vehicle_thrust_setpoint", "VehicleThrustSetpoint", 64);
  auto command = writer("vehicle_command", "VehicleCommand", 64);
  LastStatus seen;
  auto status_reader = p.make_opaque_reader(
      topic_name("", "out", "vehicle_status"), type_name("VehicleStatus"), 256, "px4:fmu-out",
      [&](const pf::dds::OpaqueSample& s) {
        std::span<const std::uint8_t> body;
        std::lock_guard lock(seen.mutex);
        if (check_sample(s.bytes, body_size<VehicleStatus>(r), &body) != SampleCheck::Ok) {
          ++seen.bad_size;
          return;
        }
        VehicleStatus v;
        decode(body, r, v);
        seen.status = v;
        ++seen.status_count;
      });
  auto ack_reader = p.make_opaque_reader(
      topic_name("", "out", "vehicle_command_ack"), type_name("VehicleCommandAck"), 256, "px4:fmu-out",
      [&](const pf::dds::OpaqueSample& s) {
        std::span<const std::uint8_t> body;
        if (check_sample(s.bytes, body_size<VehicleCommandAck>(r), &body) != SampleCheck::Ok) return;
        VehicleCommandAck a;
        decode(body, r, a);
        std::lock_guard lock(seen.mutex);
        seen.acks.push_back(a);
      });
  ASSERT_TRUE(command.wait_for_matched(1, 15s));
  ASSERT_TRUE(ocm.wait_for_matched(1, 5s));
  ASSERT_TRUE(thrust.wait_for_matched(1, 5s));
  ASSERT_TRUE(ack_reader.wait_for_matched(1, 5s));

  auto send_cmd = [&](std::uint32_t id, float p1, float p2) {
    VehicleCommand c;
    c.timestamp = realtime_us();
    c.command = id;
    c.param1 = p1;
    c.param2 = p2;
    c.target_system = 1;
    c.target_component = 1;
    c.source_system = 1;
    c.source_component = 1;
    c.from_external = true;
    command.write({to_sample(encode(c, r))});
  };
  auto beat = [&](double seconds, bool heartbeat) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (heartbeat) {
        OffboardControlMode m;
        m.timestamp = realtime_us();
        m.thrust_and_torque = true;
        ocm.write({to_sample(encode(m, r))});
      }
      BodySetpoint t;
      t.timestamp = t.timestamp_sample = realtime_us();
      t.xyz = {0, 0, -0.5f};
      thrust.write({to_sample(encode(t, r))});
      std::this_thread::sleep_for(50ms);
    }
  };

  beat(0.5, true);
  // A heartbeat of another layout (24 B) is counted, not decoded. (A 1.14 heartbeat, 14 B, cannot
  // be told from a 1.15 one: the reader receives both padded to 16.) Sent after the first beats,
  // when both sides have matched (best effort: earlier samples may be dropped).
  for (int i = 0; i < 3; ++i) ocm.write({to_sample(std::vector<std::uint8_t>(24, 1))});
  send_cmd(cmd::kDoSetMode, 1, 6);
  beat(0.2, true);
  send_cmd(cmd::kComponentArmDisarm, 1, 0);
  beat(1.0, true);
  {
    std::lock_guard lock(seen.mutex);
    ASSERT_TRUE(seen.status);
    EXPECT_EQ(seen.status->nav_state, nav::kOffboard);
    EXPECT_EQ(seen.status->arming_state, kArmingArmed);
    ASSERT_GE(seen.acks.size(), 2u);
    EXPECT_EQ(seen.acks[0].command, cmd::kDoSetMode);
    EXPECT_EQ(seen.acks[0].result, result::kAccepted);
    EXPECT_EQ(seen.acks[1].command, cmd::kComponentArmDisarm);
    EXPECT_EQ(seen.acks[1].result, result::kAccepted);
    EXPECT_EQ(seen.bad_size, 0u);
  }
  beat(1.6, false);  // setpoints go on, the heartbeat stops
  {
    std::lock_guard lock(seen.mutex);
    ASSERT_TRUE(seen.status);
    EXPECT_EQ(seen.status->nav_state, nav::kAutoLand);
    EXPECT_TRUE(seen.status->failsafe);
  }
  std::this_thread::sleep_for(700ms);  // a report period
  ASSERT_TRUE(emulator.signal(SIGTERM));
  const auto ended = emulator.wait(pf::test::rt::Seconds(30.0));
  EXPECT_TRUE(pf::test::rt::exited_zero(ended))
      << (ended ? pf::test::rt::describe_status(*ended) : "still running") << "; log "
      << emulator.log().string();

  std::ifstream in(report);
  ASSERT_TRUE(in.good());
  const auto j = nlohmann::json::parse(in);
  ASSERT_TRUE(j["layout_mismatches"].contains("rt/fmu/in/offboard_control_mode")) << j["layout_mismatches"];
  EXPECT_GE(j["layout_mismatches"]["rt/fmu/in/offboard_control_mode"]["count"].get<int>(), 1);
  EXPECT_EQ(j["layout_mismatches"]["rt/fmu/in/offboard_control_mode"]["last_body_bytes"], 24);
  ASSERT_EQ(j["offboard"]["exits"].size(), 1u);
  const double age = j["offboard"]["exits"][0]["heartbeat_age_s"];
  EXPECT_GE(age, 1.0);
  EXPECT_LT(age, 1.1);
  EXPECT_GT(j["setpoints"]["thrust"]["applied"].get<int>(), 10);
  EXPECT_GT(j["setpoints"]["thrust"]["ignored_not_offboard_armed"].get<int>(), 5);
  EXPECT_FALSE(j["setpoints"]["first_ignored_time_us"].is_null());
  EXPECT_LT(j["vehicle"]["position_ned"][2].get<double>(), -0.2) << "it flew";
}
