// Drives the recording core in-process over real DDS: known samples in, exact CSV rows out, and
// the lockstep END handshake answered only once every expected sample is on disk.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "logger/csv_format.hpp"
#include "logger/mcap_sink.hpp"
#include "logger/recorder.hpp"
#include "mcap/reader.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::logger {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// Only turns a hang into a failure; nothing asserts on how long anything took.
constexpr auto kGuard = 30s;

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() / ("pf_logger_test_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

class AckInbox {
 public:
  void push(const pf::msg::LockstepAck& ack) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      acks_.push_back(ack);
    }
    changed_.notify_all();
  }
  // First ack from node "logger", or nothing after kGuard.
  std::optional<pf::msg::LockstepAck> wait_for_logger_ack() {
    const auto acks = wait_for_logger_acks(1);
    if (acks.empty()) return std::nullopt;
    return acks.front();
  }
  std::size_t logger_acks_now() {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<std::size_t>(
        std::count_if(acks_.begin(), acks_.end(), [](const auto& a) { return a.node() == kLoggerAckNode; }));
  }
  // The acks from node "logger" once there are at least n (fewer after kGuard).
  std::vector<pf::msg::LockstepAck> wait_for_logger_acks(std::size_t n) {
    std::unique_lock<std::mutex> lock(mutex_);
    std::vector<pf::msg::LockstepAck> found;
    changed_.wait_for(lock, kGuard, [&] {
      found.clear();
      for (const auto& a : acks_) {
        if (a.node() == kLoggerAckNode) found.push_back(a);
      }
      return found.size() >= n;
    });
    return found;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<pf::msg::LockstepAck> acks_;
};

// Polls a condition that other threads make true; bounded so a bug fails instead of hanging.
template <class Predicate>
bool eventually(Predicate done) {
  const auto give_up = std::chrono::steady_clock::now() + kGuard;
  while (!done()) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

std::vector<std::string> read_lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

::testing::AssertionResult same_bits(const std::string& text, double expected) {
  char* end = nullptr;
  const double parsed = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0')
    return ::testing::AssertionFailure() << "'" << text << "' is not a number";
  if (std::memcmp(&parsed, &expected, sizeof expected) != 0) {
    return ::testing::AssertionFailure() << "'" << text << "' does not round-trip to " << expected;
  }
  return ::testing::AssertionSuccess();
}

// Values chosen to break any formatting short of 17 significant digits.
double tricky(int sample, int field) {
  static const double specials[] = {-0.0, 5e-324, 1.7976931348623157e308, -2.2250738585072014e-308};
  if (sample == 0 && field < 4) return specials[field];
  return (sample + 1) * 0.1 + field / 3.0 - 1e-9 * sample * field;
}

pf::msg::SimTruth make_truth(std::uint32_t vehicle, int k) {
  pf::msg::SimTruth m;
  m.vehicle_id(vehicle);
  m.stamp_ns(static_cast<std::uint64_t>(k) * 2'000'000u);
  m.step(static_cast<std::uint64_t>(k));
  m.position({tricky(k, 0), tricky(k, 1), tricky(k, 2)});
  m.velocity({tricky(k, 3), tricky(k, 4), tricky(k, 5)});
  m.orientation({tricky(k, 6), tricky(k, 7), tricky(k, 8), tricky(k, 9)});
  m.omega_body({tricky(k, 10), tricky(k, 11), tricky(k, 12)});
  m.thrust(tricky(k, 13));
  m.torque_body({tricky(k, 14), tricky(k, 15), tricky(k, 16)});
  return m;
}

pf::msg::ImuState make_imu(std::uint32_t vehicle, int k) {
  pf::msg::ImuState m;
  m.vehicle_id(vehicle);
  m.stamp_ns(static_cast<std::uint64_t>(k) * 2'000'000u);
  m.seq(static_cast<std::uint64_t>(k));
  m.orientation({1.0, tricky(k, 1), tricky(k, 2), tricky(k, 3)});
  m.omega_body({tricky(k, 4), tricky(k, 5), tricky(k, 6)});
  m.accel_body({tricky(k, 7), tricky(k, 8), 9.80665});
  return m;
}

pf::msg::ActuatorCommand make_command(std::uint32_t vehicle, int k) {
  pf::msg::ActuatorCommand m;
  m.vehicle_id(vehicle);
  m.stamp_ns(static_cast<std::uint64_t>(k) * 2'000'000u + 1);
  m.state_stamp_ns(static_cast<std::uint64_t>(k) * 2'000'000u);
  m.seq(static_cast<std::uint64_t>(k));
  m.thrust(tricky(k, 0) + 14.7);
  m.torque_body({tricky(k, 1), tricky(k, 2), tricky(k, 3)});
  return m;
}

pf::msg::MocapPose make_pose(std::uint32_t vehicle, int k) {
  pf::msg::MocapPose m;
  m.vehicle_id(vehicle);
  m.stamp_ns(static_cast<std::uint64_t>(k) * 10'000'000u);
  m.frame_number(static_cast<std::uint64_t>(k) + 100);
  m.tracking_valid(k % 2 == 0);
  m.position({tricky(k, 0), tricky(k, 1), tricky(k, 2)});
  m.orientation({tricky(k, 3), tricky(k, 4), tricky(k, 5), tricky(k, 6)});
  m.velocity({tricky(k, 7), tricky(k, 8), tricky(k, 9)});
  return m;
}

pf::msg::Setpoint make_setpoint(std::uint32_t vehicle, int k) {
  pf::msg::Setpoint m;
  m.vehicle_id(vehicle);
  m.stamp_ns(static_cast<std::uint64_t>(k) * 1'000'000'000u);
  m.seq(static_cast<std::uint64_t>(k));
  m.position({tricky(k, 0), tricky(k, 1), 1.0});
  m.velocity({0.0, 0.0, tricky(k, 2)});
  m.yaw(tricky(k, 3));
  return m;
}

pf::msg::ControllerStatus make_status(std::uint32_t vehicle, int k) {
  pf::msg::ControllerStatus m;
  m.vehicle_id(vehicle);
  m.stamp_ns(static_cast<std::uint64_t>(k));
  m.mode(pf::msg::MODE_FLYING);
  m.q_desired({1.0, 0.0, 0.0, tricky(k, 0)});
  m.thrust(tricky(k, 1));
  m.setpoints_rejected(static_cast<std::uint64_t>(k) * 3);
  return m;
}

pf::msg::LockstepClock make_end(std::uint32_t vehicle, std::uint64_t step, std::uint64_t mocap,
                                std::uint64_t setpoint) {
  pf::msg::LockstepClock m;
  m.vehicle_id(vehicle);
  m.step(step);
  m.stamp_ns(step * 2'000'000u);
  m.phase(pf::msg::PHASE_END);
  m.sensors({"mocap", "setpoint"});
  m.sensor_topics({dds::kMocapPose, dds::kSetpoint});
  m.published({mocap, setpoint});
  // What an unfaulted plant counts at this step: an IMU sample per step, a command per earlier step.
  m.imu_count(step + 1);
  m.command_count(step);
  return m;
}

// The expected CSV row of a message, computed the independent way: every double must parse back
// to the very same bits, every other field must match the expected text exactly.
class RowChecker {
 public:
  explicit RowChecker(std::vector<std::string> fields) : fields_(std::move(fields)) {}

  template <class T>
  void operator()(const char* name, const T& value) {
    ASSERT_LT(at_, fields_.size()) << name;
    if constexpr (std::is_same_v<T, double>) {
      EXPECT_TRUE(same_bits(fields_[at_++], value)) << name;
    } else if constexpr (std::is_same_v<T, bool>) {
      EXPECT_EQ(fields_[at_++], value ? "1" : "0") << name;
    } else if constexpr (std::is_integral_v<T>) {
      EXPECT_EQ(fields_[at_++], std::to_string(static_cast<unsigned long long>(value))) << name;
    } else if constexpr (requires { value.c_str(); }) {
      EXPECT_EQ(fields_[at_++], std::string(value.c_str())) << name;  // test strings hold no commas
    } else if constexpr (requires { value.front().c_str(); }) {
      std::string joined;  // a sequence of strings: one column, ';' between
      for (const auto& item : value) joined += (joined.empty() ? "" : ";") + std::string(item.c_str());
      EXPECT_EQ(fields_[at_++], joined) << name;
    } else if constexpr (requires { typename T::value_type; } && std::is_integral_v<typename T::value_type>) {
      std::string joined;  // a sequence of integers: one column, ';' between
      for (const auto item : value)
        joined += (joined.empty() ? "" : ";") + std::to_string(static_cast<unsigned long long>(item));
      EXPECT_EQ(fields_[at_++], joined) << name;
    } else {
      for (double v : value) {
        ASSERT_LT(at_, fields_.size()) << name;
        EXPECT_TRUE(same_bits(fields_[at_++], v)) << name;
      }
    }
  }
  bool all_used() const { return at_ == fields_.size(); }

 private:
  std::vector<std::string> fields_;
  std::size_t at_ = 0;
};

// The expected CSV row of a message, checked the independent way: every double must parse back
// to the very same bits, every integer must match its decimal text.
template <class Message>
void expect_row(const std::string& line, const Message& expected) {
  RowChecker checker(split(line));
  visit_fields(expected, checker);
  EXPECT_TRUE(checker.all_used()) << line;
}

template <class Message>
void expect_csv(const fs::path& path, const std::vector<Message>& expected) {
  const auto lines = read_lines(path);
  ASSERT_EQ(lines.size(), expected.size() + 1) << path;
  std::string header;
  for (const auto& c : csv_columns<Message>()) header += (header.empty() ? "" : ",") + c;
  EXPECT_EQ(lines[0], header);
  for (std::size_t i = 0; i < expected.size(); ++i) expect_row(lines[i + 1], expected[i]);
}

nlohmann::json read_summary(const fs::path& dir) {
  std::ifstream in(dir / kSummaryFileName);
  return nlohmann::json::parse(in);
}

// The publishing side of a test: every topic the handshake counts, plus the ack reader.
// Recorder options for a test on its own domain, with the END guard long enough that only a
// real shortfall (never a slow machine) acks short.
RecorderOptions test_options(std::uint32_t domain, const fs::path& out_dir) {
  RecorderOptions options;
  options.domain = domain;
  options.vehicle = 1;
  options.out_dir = out_dir;
  options.end_guard = kGuard;
  return options;
}

struct Publisher {
  explicit Publisher(std::uint32_t domain)
      : participant(domain, "pf-logger-test-publisher"),
        truth(participant.make_writer<pf::msg::SimTruthPubSubType>(dds::kSimTruth)),
        imu(participant.make_writer<pf::msg::ImuStatePubSubType>(dds::kImu)),
        command(participant.make_writer<pf::msg::ActuatorCommandPubSubType>(dds::kCommand)),
        pose(participant.make_writer<pf::msg::MocapPosePubSubType>(dds::kMocapPose)),
        setpoint(participant.make_writer<pf::msg::SetpointPubSubType>(dds::kSetpoint)),
        status(participant.make_writer<pf::msg::ControllerStatusPubSubType>(dds::kControllerStatus)),
        clock(participant.make_writer<pf::msg::LockstepClockPubSubType>(dds::kLockstepClock)),
        acks(participant.make_reader<pf::msg::LockstepAckPubSubType>(
            dds::kLockstepAck, [this](const pf::msg::LockstepAck& a) { inbox.push(a); })) {}

  // Every writer of a recorded topic and the ack reader must see the logger before a test
  // publishes, so nothing depends on discovery timing.
  void wait_for_logger(bool all_topics = true) {
    ASSERT_TRUE(truth.wait_for_matched(1, kGuard));
    ASSERT_TRUE(imu.wait_for_matched(1, kGuard));
    ASSERT_TRUE(command.wait_for_matched(1, kGuard));
    ASSERT_TRUE(clock.wait_for_matched(1, kGuard));
    ASSERT_TRUE(acks.wait_for_matched(1, kGuard));
    if (all_topics) {
      ASSERT_TRUE(pose.wait_for_matched(1, kGuard));
      ASSERT_TRUE(setpoint.wait_for_matched(1, kGuard));
      ASSERT_TRUE(status.wait_for_matched(1, kGuard));
    }
  }

  AckInbox inbox;
  dds::Participant participant;
  dds::Writer<pf::msg::SimTruth> truth;
  dds::Writer<pf::msg::ImuState> imu;
  dds::Writer<pf::msg::ActuatorCommand> command;
  dds::Writer<pf::msg::MocapPose> pose;
  dds::Writer<pf::msg::Setpoint> setpoint;
  dds::Writer<pf::msg::ControllerStatus> status;
  dds::Writer<pf::msg::LockstepClock> clock;
  dds::Reader<pf::msg::LockstepAck> acks;
};

template <class Message>
void publish_all(dds::Writer<Message>& writer, const std::vector<Message>& samples) {
  for (const auto& s : samples) ASSERT_TRUE(writer.write(s));
}

// What an unfaulted plant and controller publish through step `steps`: truth and IMU at every
// step including the END's, a command for each step before it.
struct PlantSamples {
  explicit PlantSamples(int steps) {
    for (int k = 0; k <= steps; ++k) truth.push_back(make_truth(1, k));
    for (int k = 0; k <= steps; ++k) imu.push_back(make_imu(1, k));
    for (int k = 0; k < steps; ++k) command.push_back(make_command(1, k));
  }
  void publish(Publisher& pub) const {
    publish_all(pub.truth, truth);
    publish_all(pub.imu, imu);
    publish_all(pub.command, command);
  }
  void expect_recorded(const fs::path& dir) const {
    expect_csv(dir / "pf_sim_truth.csv", truth);
    expect_csv(dir / "pf_vehicle_imu.csv", imu);
    expect_csv(dir / "pf_vehicle_command.csv", command);
  }
  std::vector<pf::msg::SimTruth> truth;
  std::vector<pf::msg::ImuState> imu;
  std::vector<pf::msg::ActuatorCommand> command;
};

TEST(Recorder, EndHandshakeAcksOnlyAfterEverySampleIsOnDisk) {
  TempDir dir("handshake");
  Recorder recorder(test_options(150, dir.path()));
  Publisher pub(150);
  pub.wait_for_logger();

  constexpr int kSteps = 5, kPoses = 4, kSetpoints = 3;
  std::vector<pf::msg::SimTruth> truth;
  std::vector<pf::msg::ImuState> imu;
  std::vector<pf::msg::ActuatorCommand> command;
  std::vector<pf::msg::MocapPose> pose;
  std::vector<pf::msg::Setpoint> setpoint;
  std::vector<pf::msg::ControllerStatus> status;
  // Another vehicle's samples are recorded but not counted by the handshake; published first on
  // the same writers, so in-order delivery puts them in the files before vehicle 1's.
  truth.push_back(make_truth(2, 0));
  truth.push_back(make_truth(2, 1));
  pose.push_back(make_pose(2, 7));
  for (int k = 0; k <= kSteps; ++k) truth.push_back(make_truth(1, k));
  for (int k = 0; k <= kSteps; ++k) imu.push_back(make_imu(1, k));
  for (int k = 0; k < kSteps; ++k) command.push_back(make_command(1, k));
  for (int k = 0; k < kPoses; ++k) pose.push_back(make_pose(1, k));
  for (int k = 0; k < kSetpoints; ++k) setpoint.push_back(make_setpoint(1, k));
  for (int k = 0; k < 2; ++k) status.push_back(make_status(1, k));

  // The handshake does not wait for status, so it must be recorded before END for an exact count.
  publish_all(pub.status, status);
  ASSERT_TRUE(eventually([&] { return recorder.count(dds::kControllerStatus) == status.size(); }));
  publish_all(pub.truth, truth);
  publish_all(pub.imu, imu);
  publish_all(pub.command, command);
  publish_all(pub.pose, pose);
  publish_all(pub.setpoint, setpoint);
  ASSERT_TRUE(pub.clock.write(make_end(1, kSteps, kPoses, kSetpoints)));

  const auto ack = pub.inbox.wait_for_logger_ack();
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->vehicle_id(), 1u);
  EXPECT_EQ(ack->step(), static_cast<std::uint64_t>(kSteps));
  const std::uint64_t expected_total =
      truth.size() + imu.size() + command.size() + pose.size() + setpoint.size() + status.size() + 1;
  EXPECT_EQ(ack->published_count(), expected_total);

  // The ack promises the files are complete and flushed right now, before any shutdown.
  expect_csv(dir.path() / "pf_sim_truth.csv", truth);
  expect_csv(dir.path() / "pf_vehicle_imu.csv", imu);
  expect_csv(dir.path() / "pf_vehicle_command.csv", command);
  expect_csv(dir.path() / "pf_mocap_pose.csv", pose);
  expect_csv(dir.path() / "pf_setpoint.csv", setpoint);
  expect_csv(dir.path() / "pf_controller_status.csv", status);
  expect_csv(dir.path() / "pf_lockstep_clock.csv",
             std::vector<pf::msg::LockstepClock>{make_end(1, kSteps, kPoses, kSetpoints)});
  const auto summary = read_summary(dir.path());
  EXPECT_EQ(summary["topics"]["pf/sim/truth"]["count"], truth.size());
  EXPECT_EQ(summary["topics"]["pf/sim/truth"]["file"], "pf_sim_truth.csv");
  EXPECT_EQ(summary["topics"]["pf/mocap/pose"]["count"], pose.size());
  EXPECT_EQ(summary["topics"]["pf/joystick/raw"]["count"], 0);
  EXPECT_EQ(summary["topics"].size(), std::size(dds::kAllTopics));
  EXPECT_TRUE(summary["duration_wall_s"].is_number());

  // A duplicate END (the plant re-sends until it sees the ack) is not answered twice: the next
  // ack after it, on the same in-order streams, is the one for a new END.
  ASSERT_TRUE(pub.clock.write(make_end(1, kSteps, kPoses, kSetpoints)));
  ASSERT_TRUE(pub.truth.write(make_truth(1, kSteps + 1)));
  ASSERT_TRUE(pub.imu.write(make_imu(1, kSteps + 1)));
  ASSERT_TRUE(pub.command.write(make_command(1, kSteps)));
  ASSERT_TRUE(pub.clock.write(make_end(1, kSteps + 1, kPoses, kSetpoints)));
  const auto acks = pub.inbox.wait_for_logger_acks(2);
  ASSERT_EQ(acks.size(), 2u);
  EXPECT_EQ(acks[1].step(), static_cast<std::uint64_t>(kSteps + 1));
  // + 2 clocks, truth, imu, command, and the logger's own first ack: it records pf/lockstep/ack
  // too, and Fast DDS delivers to a reader of the same process inside write().
  EXPECT_EQ(acks[1].published_count(), expected_total + 6);
  ASSERT_TRUE(eventually([&] { return recorder.end_acked_step() == std::uint64_t{kSteps + 1}; }));
  truth.push_back(make_truth(1, kSteps + 1));

  recorder.finish();
  // Header-only files exist for topics nobody published.
  EXPECT_EQ(read_lines(dir.path() / "pf_joystick_raw.csv"),
            (std::vector<std::string>{"vehicle_id,stamp_ns,device,axes,buttons,connected"}));
  expect_csv(dir.path() / "pf_sim_truth.csv", truth);
  expect_csv(dir.path() / "pf_lockstep_ack.csv", acks);
  EXPECT_EQ(read_summary(dir.path())["topics"]["pf/vehicle/imu"]["count"], imu.size() + 1);
}

TEST(Recorder, EndBeforeItsSamplesWaitsForThem) {
  TempDir dir("late_samples");
  Recorder recorder(test_options(151, dir.path()));
  Publisher pub(151);
  pub.wait_for_logger();

  constexpr int kSteps = 3;
  ASSERT_TRUE(pub.clock.write(make_end(1, kSteps, 2, 1)));
  const PlantSamples plant(kSteps);
  const std::vector<pf::msg::MocapPose> pose{make_pose(1, 0), make_pose(1, 1)};
  const std::vector<pf::msg::Setpoint> setpoint{make_setpoint(1, 0)};
  plant.publish(pub);
  publish_all(pub.pose, pose);
  publish_all(pub.setpoint, setpoint);

  const auto ack = pub.inbox.wait_for_logger_ack();
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->step(), static_cast<std::uint64_t>(kSteps));
  EXPECT_EQ(ack->published_count(), 4u + 4u + 3u + 2u + 1u + 1u);
  plant.expect_recorded(dir.path());
  expect_csv(dir.path() / "pf_mocap_pose.csv", pose);
  expect_csv(dir.path() / "pf_setpoint.csv", setpoint);
}

// A second mocap (or any sensor) is one more entry of the clock's lists: the END waits for the
// sum of the counts of every sensor of a topic.
TEST(Recorder, EndWaitsForEverySensorOfATopic) {
  TempDir dir("two_mocaps");
  Recorder recorder(test_options(159, dir.path()));
  Publisher pub(159);
  pub.wait_for_logger();

  constexpr int kSteps = 3;
  pf::msg::LockstepClock end = make_end(1, kSteps, 0, 0);
  end.sensors({"mocap", "setpoint", "mocap2", "joystick-replay"});
  end.sensor_topics({dds::kMocapPose, dds::kSetpoint, dds::kMocapPose, ""});  // the last never acked
  end.published({2, 0, 3, 0});
  ASSERT_TRUE(pub.clock.write(end));
  const PlantSamples plant(kSteps);
  std::vector<pf::msg::MocapPose> pose;
  for (int k = 0; k < 5; ++k) pose.push_back(make_pose(1, k));
  plant.publish(pub);
  // The first source's two frames alone do not complete the step...
  publish_all(pub.pose, std::vector<pf::msg::MocapPose>(pose.begin(), pose.begin() + 2));
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  EXPECT_EQ(pub.inbox.logger_acks_now(), 0u) << "END acked with 2 of the 5 poses the two sources count";
  // ...the second source's three do.
  publish_all(pub.pose, std::vector<pf::msg::MocapPose>(pose.begin() + 2, pose.end()));
  const auto ack = pub.inbox.wait_for_logger_ack();
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->step(), static_cast<std::uint64_t>(kSteps));
  EXPECT_EQ(ack->published_count(), 4u + 4u + 3u + 5u + 1u);
  plant.expect_recorded(dir.path());
  expect_csv(dir.path() / "pf_mocap_pose.csv", pose);
}

// The plant's recorder window relies on this: an ack for step s means every sample the plant
// and the controller published up to that step's CONTROL phase is recorded, and acks keep coming
// (at least every RECORDER_PROGRESS_EVERY steps) as recording advances.
TEST(Recorder, ProgressAcksNeverRunAheadOfWhatIsRecorded) {
  TempDir dir("progress");
  Recorder recorder(test_options(157, dir.path()));
  Publisher pub(157);
  pub.wait_for_logger();

  constexpr std::uint64_t kSteps = 60;
  constexpr std::uint64_t kCommandsFirst =
      20;  // commands of steps 0..19: CONTROL 20 is the last complete one
  for (std::uint64_t k = 0; k < kSteps; ++k) {
    ASSERT_TRUE(pub.truth.write(make_truth(1, static_cast<int>(k))));
    ASSERT_TRUE(pub.imu.write(make_imu(1, static_cast<int>(k))));
    pf::msg::LockstepClock control = make_end(1, k, 0, 0);
    control.phase(pf::msg::PHASE_CONTROL);
    ASSERT_TRUE(pub.clock.write(control));
    if (k < kCommandsFirst) {
      ASSERT_TRUE(pub.command.write(make_command(1, static_cast<int>(k))));
    }
  }
  ASSERT_TRUE(eventually([&] { return recorder.count(dds::kCommand) == kCommandsFirst; }));
  ASSERT_TRUE(eventually([&] { return recorder.count(dds::kSimTruth) == kSteps; }));
  auto acks = pub.inbox.wait_for_logger_acks(1);
  ASSERT_FALSE(acks.empty());
  // Give a wrong ack time to show up before judging the highest one.
  std::this_thread::sleep_for(300ms);
  acks = pub.inbox.wait_for_logger_acks(1);
  EXPECT_LE(acks.back().step(), kCommandsFirst) << "acked a step whose commands were not recorded";
  EXPECT_GE(acks.back().step() + pf::msg::RECORDER_PROGRESS_EVERY, kCommandsFirst + 1);

  for (std::uint64_t k = kCommandsFirst; k < kSteps; ++k)
    ASSERT_TRUE(pub.command.write(make_command(1, static_cast<int>(k))));
  ASSERT_TRUE(eventually([&] {
    const auto now = pub.inbox.wait_for_logger_acks(1);
    return now.back().step() + pf::msg::RECORDER_PROGRESS_EVERY >= kSteps;
  }));
  acks = pub.inbox.wait_for_logger_acks(1);
  for (std::size_t i = 1; i < acks.size(); ++i) EXPECT_GT(acks[i].step(), acks[i - 1].step());
  EXPECT_LT(acks.back().step(), kSteps);
}

TEST(Recorder, GuardTimeoutAcksWithWhatArrivedAndIgnoresOtherVehicles) {
  TempDir dir("guard");
  RecorderOptions options = test_options(152, dir.path());
  options.end_guard = 200ms;
  Recorder recorder(options);
  Publisher pub(152);
  pub.wait_for_logger();

  publish_all(pub.truth, std::vector<pf::msg::SimTruth>{make_truth(1, 0), make_truth(1, 1)});
  ASSERT_TRUE(eventually([&] { return recorder.count(dds::kSimTruth) == 2; }));
  // Same writer, so vehicle 2's END is delivered (and must be ignored) before vehicle 1's.
  ASSERT_TRUE(pub.clock.write(make_end(2, 99, 0, 0)));
  ASSERT_TRUE(pub.clock.write(make_end(1, 10, 0, 0)));

  const auto ack = pub.inbox.wait_for_logger_ack();
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->step(), 10u);
  EXPECT_EQ(ack->vehicle_id(), 1u);
  EXPECT_EQ(ack->published_count(), 2u + 2u);  // two truth samples, two clock samples
  EXPECT_EQ(read_lines(dir.path() / "pf_sim_truth.csv").size(), 3u);
}

TEST(Recorder, TopicFilterLimitsFilesAndReadinessWaitsForWriters) {
  TempDir dir("filter");
  RecorderOptions options = test_options(153, dir.path());
  options.topic_regex = "^pf/(sim|vehicle/(imu|command))";
  options.ready_topics = {dds::kSimTruth};
  Recorder recorder(options);
  EXPECT_EQ(recorder.recorded_topics(),
            (std::vector<std::string>{"pf/vehicle/imu", "pf/vehicle/command", "pf/sim/truth"}));
  EXPECT_FALSE(recorder.ready());  // nobody writes pf/sim/truth on this domain yet

  Publisher pub(153);
  pub.wait_for_logger(false);
  ASSERT_TRUE(eventually([&] { return recorder.ready(); }));

  ASSERT_TRUE(pub.truth.write(make_truth(1, 0)));
  ASSERT_TRUE(pub.imu.write(make_imu(1, 0)));
  ASSERT_TRUE(pub.status.write(make_status(1, 0)));    // not recorded
  ASSERT_TRUE(pub.clock.write(make_end(1, 0, 5, 5)));  // mocap/setpoint not recorded: not awaited
  const auto ack = pub.inbox.wait_for_logger_ack();
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->published_count(), 2u);  // the clock itself is read but not recorded
  recorder.finish();

  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir.path())) files.push_back(entry.path().filename());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"pf_sim_truth.csv", "pf_vehicle_command.csv",
                                             "pf_vehicle_imu.csv", "summary.json"}));
  const auto summary = read_summary(dir.path());
  EXPECT_EQ(summary["topics"].size(), 3u);
  EXPECT_EQ(summary["topics"]["pf/vehicle/imu"]["count"], 1);
  EXPECT_EQ(summary["topics"]["pf/vehicle/command"]["count"], 0);
}

// `pf-bag ARGS...` (built beside pf-logger): its stdout; stderr goes to `err` if given.
std::string run_pf_bag(const std::vector<std::string>& args, int& exit_code,
                       const fs::path& err = "/dev/null") {
  const fs::path exe = fs::path(PF_LOGGER_EXE).parent_path() / "pf-bag";
  EXPECT_TRUE(fs::exists(exe)) << exe << " is missing: build the pf-bag target too";
  std::string command = "'" + exe.string() + "'";
  for (const auto& a : args) command += " '" + a + "'";
  command += " 2>'" + err.string() + "'";
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    exit_code = -1;
    return out;
  }
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  const int status = ::pclose(pipe);
  exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

nlohmann::json pf_bag_info_json(const fs::path& file) {
  int exit_code = 0;
  const std::string out = run_pf_bag({"info", "--json", file.string()}, exit_code);
  EXPECT_EQ(exit_code, 0) << "pf-bag info --json " << file;
  return exit_code == 0 ? nlohmann::json::parse(out) : nlohmann::json();
}

bool wait_for_publication_matches(eprosima::fastdds::dds::DataWriter* writer, int n) {
  return eventually([&] {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    using eprosima::fastrtps::types::ReturnCode_t;
    return writer->get_publication_matched_status(status) == ReturnCode_t::RETCODE_OK &&
           status.current_count == n;
  });
}

// Realtime QoS loses samples on a busy machine, but a test cannot rely on loss (or on its absence)
// from best-effort delivery. What is deterministic: samples the writer publishes while no reader
// of the recorder matches it. The IMU writer's publisher moves to a DDS partition the recorder's
// subscriber is not in, writes kHidden samples (each takes a sequence number; volatile
// durability never resends them), and moves back, so the recorder sees that writer's sequence
// numbers jump by exactly kHidden. pf/sim/truth, a few samples on the same participant with
// nothing hidden, is the topic whose count must be 0.
TEST(Recorder, RealtimeGapsReachSummaryMcapMetadataAndPfBag) {
  namespace fdds = eprosima::fastdds::dds;
  using eprosima::fastrtps::types::ReturnCode_t;
  constexpr std::uint32_t kDomain = 158;
  constexpr int kBefore = 3, kHidden = 4, kAfter = 2, kTruth = 6;
  TempDir dir("realtime_gaps");
  const fs::path mcap_path = dir.path() / "recording.mcap";

  RecorderOptions options = test_options(kDomain, dir.path());
  options.qos = dds::QosSet::RealtimeRecorder;
  options.topic_regex = "^pf/(vehicle/imu|sim/truth)$";
  options.ready_topics = {dds::kImu};  // ready() turns false while the IMU reader has no writer
  options.write_csv = false;
  mcap::WriterOptions writer_options;
  writer_options.profile = "passiflight";
  writer_options.library = "pf-logger";
  auto recording = std::make_shared<McapRecording>(mcap_path, writer_options);
  options.extra_sinks.push_back(mcap_sink_factory(recording));
  Recorder recorder(options);

  dds::Participant participant(kDomain, "pf-logger-test-realtime");
  auto truth = participant.make_writer<pf::msg::SimTruthPubSubType>(dds::kSimTruth, dds::QosSet::Realtime);
  fdds::DomainParticipant* native = participant.native();
  fdds::TypeSupport imu_type(new pf::msg::ImuStatePubSubType());
  ASSERT_EQ(imu_type.register_type(native), ReturnCode_t::RETCODE_OK);
  fdds::Topic* imu_topic = native->create_topic(dds::kImu, imu_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(imu_topic, nullptr);
  fdds::Publisher* publisher = native->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  ASSERT_NE(publisher, nullptr);
  fdds::DataWriter* imu = publisher->create_datawriter_with_profile(
      imu_topic, dds::qos_profile_name(dds::kImu, dds::QosSet::Realtime));
  ASSERT_NE(imu, nullptr);
  auto write_imu = [&](int k) {
    pf::msg::ImuState m = make_imu(1, k);
    return imu->write(&m);
  };
  // "" is the default partition, the recorder's; Fast DDS 2.9 does not pass an emptied
  // partition list on to the writer, so the way back names it.
  auto move_publisher = [&](const char* partition) {
    fdds::PublisherQos qos = publisher->get_qos();
    qos.partition().clear();
    qos.partition().push_back(partition);
    return publisher->set_qos(qos) == ReturnCode_t::RETCODE_OK;
  };

  ASSERT_TRUE(truth.wait_for_matched(1, kGuard));
  ASSERT_TRUE(wait_for_publication_matches(imu, 1));
  ASSERT_TRUE(eventually([&] { return recorder.ready(); }));
  for (int k = 0; k < kTruth; ++k) ASSERT_TRUE(truth.write(make_truth(1, k)));
  int k = 0;
  for (; k < kBefore; ++k) ASSERT_TRUE(write_imu(k));
  ASSERT_TRUE(eventually([&] { return recorder.count(dds::kImu) == kBefore; }));

  ASSERT_TRUE(move_publisher("pf-logger-test-hidden"));
  // Both ends must have let go: the writer stops sending, the reader forgets the writer.
  ASSERT_TRUE(wait_for_publication_matches(imu, 0));
  ASSERT_TRUE(eventually([&] { return !recorder.ready(); }));
  for (; k < kBefore + kHidden; ++k) ASSERT_TRUE(write_imu(k));

  ASSERT_TRUE(move_publisher(""));
  // A best-effort reader drops data from a writer it has not matched (again) yet.
  ASSERT_TRUE(wait_for_publication_matches(imu, 1));
  ASSERT_TRUE(eventually([&] { return recorder.ready(); }));
  for (; k < kBefore + kHidden + kAfter; ++k) ASSERT_TRUE(write_imu(k));
  ASSERT_TRUE(eventually([&] { return recorder.count(dds::kImu) == kBefore + kAfter; }));
  ASSERT_TRUE(eventually([&] { return recorder.count(dds::kSimTruth) == kTruth; }));

  // What a logger killed now leaves: completed chunks, no summary, no gap records.
  recording->commit();
  fs::copy_file(mcap_path, dir.path() / "killed.mcap");

  recorder.finish();
  // pf-logger's clean stop (services/logger/main.cpp).
  recording->write_recorder_metadata(recorder.gaps(), options.qos);
  recording->close();
  ASSERT_EQ(publisher->delete_contained_entities(), ReturnCode_t::RETCODE_OK);
  ASSERT_EQ(native->delete_publisher(publisher), ReturnCode_t::RETCODE_OK);
  ASSERT_EQ(native->delete_topic(imu_topic), ReturnCode_t::RETCODE_OK);

  const auto summary = read_summary(dir.path());
  EXPECT_EQ(summary["topics"][dds::kImu]["gaps"], kHidden);
  EXPECT_EQ(summary["topics"][dds::kImu]["count"], kBefore + kAfter);
  EXPECT_EQ(summary["topics"][dds::kSimTruth]["gaps"], 0);

  mcap::Reader reader;
  reader.open(mcap_path);
  const auto& metadata = reader.metadata();
  ASSERT_EQ(metadata.count(kGapsMetadataName), 1u);
  const std::map<std::string, std::string> expected_gaps{{dds::kImu, std::to_string(kHidden)},
                                                         {dds::kSimTruth, "0"}};
  EXPECT_EQ(metadata.at(kGapsMetadataName), expected_gaps);
  ASSERT_EQ(metadata.count(kRecorderMetadataName), 1u);
  EXPECT_EQ(metadata.at(kRecorderMetadataName), (std::map<std::string, std::string>{{"qos", "realtime"}}));

  const auto info = pf_bag_info_json(mcap_path);
  ASSERT_TRUE(info.is_object());
  EXPECT_EQ(info["topics"][dds::kImu]["gaps"], summary["topics"][dds::kImu]["gaps"]);
  EXPECT_EQ(info["topics"][dds::kImu]["count"], summary["topics"][dds::kImu]["count"]);
  EXPECT_EQ(info["topics"][dds::kSimTruth]["gaps"], 0);
  EXPECT_EQ(info["recorder"]["qos"], "realtime");
  EXPECT_TRUE(info["gaps_recorded"].get<bool>());
  int exit_code = 0;
  const std::string text = run_pf_bag({"info", mcap_path.string()}, exit_code);
  EXPECT_EQ(exit_code, 0);
  EXPECT_NE(text.find("recorder:    realtime QoS\n"), std::string::npos) << text;
  EXPECT_NE(text.find("gaps:        " + std::to_string(kHidden) + " samples missing"), std::string::npos)
      << text;
  const auto imu_line = text.find("  " + std::string(dds::kImu) + " ");
  ASSERT_NE(imu_line, std::string::npos) << text;
  const std::string line = text.substr(imu_line, text.find('\n', imu_line) - imu_line);
  const std::string gaps_column = " " + std::to_string(kHidden) + " gaps";
  ASSERT_GT(line.size(), gaps_column.size()) << line;
  EXPECT_EQ(line.substr(line.size() - gaps_column.size()), gaps_column) << line;

  // The unfinished file is salvaged, and its gaps are unknown, not zero.
  const auto killed = pf_bag_info_json(dir.path() / "killed.mcap");
  ASSERT_TRUE(killed.is_object());
  EXPECT_TRUE(killed["salvaged"].get<bool>());
  EXPECT_FALSE(killed["gaps_recorded"].get<bool>());
  EXPECT_FALSE(killed.contains("recorder"));
  EXPECT_EQ(killed["topics"][dds::kImu]["count"], kBefore + kAfter);
  EXPECT_FALSE(killed["topics"][dds::kImu].contains("gaps"));
  EXPECT_FALSE(killed["topics"][dds::kSimTruth].contains("gaps"));
  const std::string killed_text = run_pf_bag({"info", (dir.path() / "killed.mcap").string()}, exit_code);
  EXPECT_EQ(exit_code, 0);
  EXPECT_NE(killed_text.find("gaps:        not recorded (file not closed by pf-logger)\n"), std::string::npos)
      << killed_text;
  EXPECT_EQ(killed_text.find(" gaps\n"), std::string::npos) << killed_text;
}

TEST(Recorder, BadSetupFailsWithOneLineErrorNamingTheCause) {
  TempDir dir("bad_setup");
  fs::create_directories(dir.path());
  std::ofstream(dir.path() / "plain_file") << "x";
  RecorderOptions options;
  options.domain = 154;  // never reached: setup fails before DDS

  options.out_dir = dir.path() / "plain_file" / "logger";
  try {
    Recorder recorder(options);
    FAIL() << "an output directory below a regular file was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot create output directory"), std::string::npos) << what;
    EXPECT_NE(what.find((dir.path() / "plain_file" / "logger").string()), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }

  options.out_dir = dir.path() / "out";
  options.ready_topics = {"pf/no/such"};
  EXPECT_THROW(Recorder recorder(options), std::invalid_argument);
  options.ready_topics = {dds::kJoystickRaw};
  options.topic_regex = "truth";
  EXPECT_THROW(Recorder recorder(options), std::invalid_argument);
  options.ready_topics = {};
  options.topic_regex = "[";
  EXPECT_THROW(Recorder recorder(options), std::invalid_argument);
}

TEST(Recorder, UnwritableFileFailsTheStart) {
  TempDir dir("unwritable");
  fs::create_directories(dir.path() / "pf_sim_truth.csv");  // a directory where the file goes
  RecorderOptions options;
  options.domain = 154;  // never reached: setup fails before DDS
  options.out_dir = dir.path();
  try {
    Recorder recorder(options);
    FAIL() << "an unopenable CSV file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pf_sim_truth.csv"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pf::logger
