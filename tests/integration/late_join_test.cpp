// Realtime QoS, multi-process: a vehicle that joins 2 s after the controller started commanding is
// handed no old command. The late vehicle is this test's own reader with the vehicle's QoS.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "dds/app.hpp"
#include "stack_harness.hpp"

using namespace pf::test;

namespace {
constexpr int kDomain = 136;
constexpr int64_t kCommandPeriodNs = 2'000'000;  // lab profile: 500 Hz

int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}
int64_t source_ns(const eprosima::fastdds::dds::SampleInfo& info) {
  return static_cast<int64_t>(info.source_timestamp.seconds()) * 1'000'000'000 + info.source_timestamp.nanosec();
}
}  // namespace

TEST(StackRealtimeQos, LateJoiningVehicleGetsNoCommandOlderThanOnePeriod) {
  const auto dir = fresh_dir("late-join");
  // No ARM and no recorder: the controller commands (zero thrust while not armed) on every IMU
  // sample, which is all this test needs.
  write_file(dir / "launch.yaml",
             "name: late-join\n"
             "processes:\n"
             "  - name: controller\n    exec: pf-controller\n    args: [\"--clock\", \"realtime\", \"--profile\", \"lab\"]\n"
             "  - name: mocap\n    exec: pf-mocap\n    args: [\"--clock\", \"realtime\", \"--profile\", \"lab\"]\n"
             "  - name: setpoint\n    exec: pf-setpoint\n    args: [\"--clock\", \"realtime\", \"--mission\", \"hover\"]\n"
             "  - name: plant\n    exec: pf-plant\n    required: true\n"
             "    args: [\"--clock\", \"realtime\", \"--profile\", \"lab\", \"--duration\", \"8\"]\n");
  CommandResult launched;
  std::thread stack([&] { launched = launch((dir / "launch.yaml").string(), dir / "run", kDomain); });

  pf::dds::Participant participant(kDomain, "pf-test-late-vehicle");
  // When the controller has been commanding: its commands reach a witness that joined early.
  std::atomic<uint64_t> witnessed{0};
  auto witness = participant.make_reader<pf::msg::ActuatorCommandPubSubType>(
      pf::dds::kCommand, [&](const auto&) { ++witnessed; }, pf::dds::QosSet::Realtime);
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (witnessed.load() == 0 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GT(witnessed.load(), 0u) << "the controller never commanded";
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const uint64_t before_join = witnessed.load();

  std::mutex mutex;
  std::vector<std::pair<int64_t, uint64_t>> received;  // (source timestamp, seq)
  const int64_t joined_ns = wall_ns();
  auto vehicle = participant.make_reader_with_info<pf::msg::ActuatorCommandPubSubType>(
      pf::dds::kCommand,
      [&](const pf::msg::ActuatorCommand& c, const eprosima::fastdds::dds::SampleInfo& info) {
        std::lock_guard lock(mutex);
        received.emplace_back(source_ns(info), c.seq());
      },
      pf::dds::QosSet::Realtime);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  participant.close();
  stack.join();
  EXPECT_EQ(launched.exit_code, 0) << read_file(dir / "run.launch.err");

  EXPECT_GT(before_join, 500u) << "the controller commanded for 2 s before the vehicle joined";
  ASSERT_GT(received.size(), 100u) << "the late vehicle got no command stream";
  // Nothing written before the join (minus one period of delivery) reached it.
  EXPECT_GE(received.front().first, joined_ns - kCommandPeriodNs)
      << "the first command the late vehicle got was written " << (joined_ns - received.front().first) / 1e6
      << " ms before it joined (seq " << received.front().second << ")";
  for (std::size_t i = 1; i < received.size(); ++i) EXPECT_GT(received[i].second, received[i - 1].second);
}
