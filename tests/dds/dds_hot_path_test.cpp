// What Fast DDS allocates per sample on the realtime path the vehicle waits for: the IMU written
// by the plant's loop (its thread) and received by the controller (a receive thread), with the
// realtime participant and topic QoS of the stack. The code around it allocates nothing
// (tests/hot_path); this says what DDS does: nothing to write a best-effort sample, ten inside
// Fast DDS to write a reliable one, one inside Fast DDS to receive either.
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <utility>

#include "allocation_counter.hpp"
#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "dds_test_support.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::dds::test {
namespace {

constexpr std::size_t kWarmUp = 500;
constexpr std::size_t kCounted = 1000;

struct Allocations {
  uint64_t in_writes = 0;    // over kCounted writes
  uint64_t in_receives = 0;  // over `receives`
  std::size_t receives = 0;  // consecutive samples that came on the same receive thread
};

// Writes kWarmUp + kCounted samples of `topic` from `from`, each received by `to` before the next
// goes (as in the 1 kHz loop; nor is a best-effort sample overwritten unseen), and counts the
// allocations of the steady part on the writing thread and on the receive thread.
template <class PubSubType, class Fill>
Allocations count_allocations(Participant& from, Participant& to, const char* topic, Fill fill) {
  using T = typename PubSubType::type;
  // The receive thread's own count at each sample, kept without allocating.
  std::array<uint64_t, kWarmUp + kCounted> at_sample{};
  std::array<std::thread::id, kWarmUp + kCounted> on_thread{};
  std::atomic<std::size_t> received{0};
  auto writer = from.make_writer<PubSubType>(topic, QosSet::Realtime);
  auto reader = to.make_reader<PubSubType>(
      topic,
      [&](const T& sample) {
        const std::size_t k = sample.seq();
        if (k < at_sample.size()) {
          at_sample[k] = pf::test::thread_allocations();
          on_thread[k] = std::this_thread::get_id();
        }
        received.fetch_add(1);
      },
      QosSet::Realtime);
  Allocations a;
  EXPECT_TRUE(writer.wait_for_matched(1, kGuard));
  EXPECT_TRUE(reader.wait_for_matched(1, kGuard));
  T sample;
  for (std::size_t k = 0; k < kWarmUp + kCounted; ++k) {
    fill(sample, k);
    const pf::test::AllocationScope write_scope;
    EXPECT_TRUE(writer.write(sample));
    if (k >= kWarmUp) a.in_writes += write_scope.count();
    const auto give_up = std::chrono::steady_clock::now() + kGuard;
    while (received.load() <= k && std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    if (received.load() <= k) {
      ADD_FAILURE() << topic << ": sample " << k << " did not arrive";
      return a;
    }
  }
  // Per receive thread, the allocations between two consecutive samples are all it did for the
  // later one: parsing, the history, the take, the callback.
  for (std::size_t k = kWarmUp + 1; k < at_sample.size(); ++k) {
    if (on_thread[k] != on_thread[k - 1]) continue;
    a.in_receives += at_sample[k] - at_sample[k - 1];
    ++a.receives;
  }
  EXPECT_GT(a.receives, kCounted / 2) << topic << ": the samples came on too many threads to judge";
  return a;
}

// The IMU (best effort) from the plant to the controller and the command (reliable) back.
TEST_F(DdsTest, TheRealtimeLoopsSamplesAllocateOnlyInsideFastDds) {
  const auto domain = claim_domain(138);
  // Two participants of one process would hand samples over in memory (intra-process delivery);
  // the plant and the controller are two processes, so this goes through the transport as theirs.
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  Participant plant(domain, "pf-test-alloc-plant", participant_profile_for(QosSet::Realtime));
  Participant controller(domain, "pf-test-alloc-controller", participant_profile_for(QosSet::Realtime));

  const Allocations imu = count_allocations<pf::msg::ImuStatePubSubType>(
      plant, controller, kImu, [](pf::msg::ImuState& m, std::size_t k) {
        m.vehicle_id(1);
        m.seq(k);
        m.stamp_ns(k * 1'000'000);
        m.orientation({1, 0, 0, 0});
        m.omega_body({1e-3 * static_cast<double>(k % 7), 0, 0});
      });
  const Allocations command = count_allocations<pf::msg::ActuatorCommandPubSubType>(
      controller, plant, kCommand, [](pf::msg::ActuatorCommand& m, std::size_t k) {
        m.vehicle_id(1);
        m.seq(k);
        m.stamp_ns(k * 1'000'000);
        m.state_stamp_ns(k * 1'000'000);
        m.thrust(4.0 + 1e-3 * static_cast<double>(k % 7));
      });
  // The best-effort IMU: nothing. The reliable command: 10 per write with one reader matched,
  // measured, all inside Fast DDS 2.9's StatefulWriter (unsent_change_added_to_history and
  // check_acked_status build a std::function per walk over the matched readers); what is ours on
  // that path (the writer handle, the sample) adds nothing, which the IMU's 0 shows.
  EXPECT_EQ(imu.in_writes, 0u) << "imu: allocations in " << kCounted << " writes";
  EXPECT_LE(command.in_writes, 10 * kCounted) << "command: allocations in " << kCounted << " writes";
  for (const auto& [name, a] : {std::pair{"imu", imu}, std::pair{"command", command}}) {
    // One each, measured, inside Fast DDS 2.9 (DataReaderHistory::add_to_instance, under the
    // reader's change_received): its history allocates per keyed sample, and no QoS of ours
    // changes that. Anything more would be ours: the listener, the take, the callback.
    EXPECT_LE(a.in_receives, a.receives) << name << ": allocations in " << a.receives << " receptions";
    RecordProperty(std::string(name) + "_allocations_per_write",
                   std::to_string(static_cast<double>(a.in_writes) / kCounted));
    RecordProperty(std::string(name) + "_allocations_per_receive",
                   std::to_string(static_cast<double>(a.in_receives) / static_cast<double>(a.receives)));
  }
}

}  // namespace
}  // namespace pf::dds::test
