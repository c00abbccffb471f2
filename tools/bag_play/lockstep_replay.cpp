// "Replay closes the loop": a recorded lockstep flight's inputs (set-points, poses, IMU) are fed
// to a fresh pf-controller step by step, exactly as the plant did, and its commands are
// recorded. A deterministic controller must then answer with the very same commands.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bag_play/play_options.hpp"
#include "bag_play/recorded_channels.hpp"
#include "bag_play/recorded_sample.hpp"
#include "dds/participant.hpp"
#include "dds/raw_publisher.hpp"
#include "dds/stop_signal.hpp"
#include "dds/topics.hpp"
#include "logger/topic_codec.hpp"
#include "mcap/reader.hpp"
#include "passiflightPubSubTypes.h"
#include "support/lockstep_ack.hpp"

namespace pf::bag {

namespace {

struct RecordedSample {
  std::vector<std::uint8_t> bytes;
  std::uint64_t stamp_ns = 0;
  std::uint64_t seq = 0;  // an IMU sample's: the plant's step
};

struct Step {
  std::uint64_t step = 0;
  std::uint64_t stamp_ns = 0;
  // From the recorded clocks (see load), summed over the sensors of each topic; when absent,
  // inputs stamped <= stamp_ns are due.
  std::optional<std::uint64_t> pose_count;
  std::optional<std::uint64_t> setpoint_count;
  void count_from(const pf::msg::LockstepClock& clock) {
    const auto sensors = pf::service::sensor_counts(clock);
    pose_count = pf::lockstep::due_on(sensors, pf::dds::kMocapPose);
    setpoint_count = pf::lockstep::due_on(sensors, pf::dds::kSetpoint);
  }
};

template <class PubSubType>
typename PubSubType::type decode(const std::vector<std::uint8_t>& bytes, const RecordedChannel& channel,
                                 const std::string& where) {
  return decode_channel_sample<PubSubType>(bytes, channel, where);
}

// The IMU samples, poses and set-points go to the controller as recorded: they must be of this
// build's types, which its readers decode.
void require_this_builds_type(const std::filesystem::path& file, const RecordedChannel& channel) {
  if (channel.same_type_as_this_build()) return;
  throw std::runtime_error(file.string() + ": " + channel.topic +
                           " was recorded with an IDL other than this build's (" + channel.type_change() +
                           "), so a controller of this build cannot read it as recorded; replay it with the "
                           "version of passiflight that made it");
}

// The lockstep sensors' recorded acks, read back through the lockstep library as the plant read
// them: a sensor's count at step k is its last ack of a step <= k, plus the frames a promise of
// that ack has had since. Steps are counted in order, once each.
class SensorAnswers {
 public:
  SensorAnswers(const std::vector<pf::msg::LockstepClock>& clocks,
                const std::vector<pf::msg::LockstepAck>& acks) {
    for (const auto& c : clocks) {
      for (const auto& name : c.sensors()) {
        if (std::find(names_.begin(), names_.end(), name.to_string()) == names_.end())
          names_.push_back(name.to_string());
      }
    }
    for (const auto& a : acks) {
      if (std::find(names_.begin(), names_.end(), a.node().to_string()) != names_.end()) acks_.push_back(a);
    }
    std::stable_sort(acks_.begin(), acks_.end(),
                     [](const auto& a, const auto& b) { return a.step() < b.step(); });
  }
  bool complete() const {
    return !names_.empty() && std::all_of(names_.begin(), names_.end(), [&](const std::string& n) {
      return std::any_of(acks_.begin(), acks_.end(),
                         [&](const auto& a) { return a.node().to_string() == n; });
    });
  }
  void count(std::uint64_t plant_step, std::uint64_t stamp_ns, Step& step) {
    for (; next_ < acks_.size() && acks_[next_].step() <= plant_step; ++next_)
      ledger_.record(acks_[next_].node().to_string(), pf::service::ledger_answer(acks_[next_]));
    ledger_.enter_step(plant_step, stamp_ns);
    const auto counts = ledger_.counts(names_);
    step.pose_count = pf::lockstep::due_on(counts, pf::dds::kMocapPose);
    step.setpoint_count = pf::lockstep::due_on(counts, pf::dds::kSetpoint);
  }

 private:
  std::vector<std::string> names_;
  std::vector<pf::msg::LockstepAck> acks_;  // the sensors', by step
  std::size_t next_ = 0;
  pf::lockstep::AckLedger ledger_;
};

struct Recording {
  std::vector<RecordedSample> setpoints, poses, imus;
  std::vector<Step> steps;
  std::optional<pf::msg::LockstepClock> end_clock;
  std::string setpoint_type, pose_type, imu_type;
};

Recording load(const std::filesystem::path& file) {
  pf::mcap::Reader reader;
  open_recording(reader, file);
  const auto channels = recorded_channels(file, reader.summary());
  Recording rec;
  std::vector<pf::msg::LockstepClock> clocks;
  std::vector<pf::msg::LockstepAck> acks;
  reader.for_each_message([&](const pf::mcap::MessageView& m) {
    const auto& channel = channels.at(m.channel_id);
    const auto* data = reinterpret_cast<const std::uint8_t*>(m.data.data());
    std::vector<std::uint8_t> bytes(data, data + m.data.size());
    const std::string where = file.string() + ": " + channel.topic + " message " + std::to_string(m.sequence);
    if (channel.topic == pf::dds::kSetpoint) {
      require_this_builds_type(file, channel);
      rec.setpoint_type = channel.type_name;
      auto s = decode<pf::msg::SetpointPubSubType>(bytes, channel, where);
      rec.setpoints.push_back({std::move(bytes), s.stamp_ns()});
    } else if (channel.topic == pf::dds::kMocapPose) {
      require_this_builds_type(file, channel);
      rec.pose_type = channel.type_name;
      auto p = decode<pf::msg::MocapPosePubSubType>(bytes, channel, where);
      rec.poses.push_back({std::move(bytes), p.stamp_ns()});
    } else if (channel.topic == pf::dds::kImu) {
      require_this_builds_type(file, channel);
      rec.imu_type = channel.type_name;
      auto i = decode<pf::msg::ImuStatePubSubType>(bytes, channel, where);
      rec.imus.push_back({std::move(bytes), i.stamp_ns(), i.seq()});
    } else if (channel.topic == pf::dds::kLockstepAck) {
      acks.push_back(decode<pf::msg::LockstepAckPubSubType>(bytes, channel, where));
    } else if (channel.topic == pf::dds::kLockstepClock) {
      clocks.push_back(decode<pf::msg::LockstepClockPubSubType>(bytes, channel, where));
    }
  });
  if (rec.imus.empty())
    throw std::runtime_error(file.string() + ": no " + std::string(pf::dds::kImu) + " messages to replay");
  // Steps come from the IMU samples (one per step; the plant publishes one more with PHASE_END),
  // because the recorder may have lost clock samples: the clock is KEEP_LAST and re-sent. The
  // input counts of a step come from its recorded PHASE_CONTROL sample when there is one (no
  // sensor published at that step); else from the next step's clock of any phase, whose counts
  // are what the sensors' acks of this step said.
  std::map<std::uint64_t, const pf::msg::LockstepClock*> control_by_stamp, any_by_stamp;
  std::optional<std::uint64_t> last_control_stamp;
  for (const auto& c : clocks) {
    if (c.phase() == pf::msg::PHASE_END) {
      if (!rec.end_clock) rec.end_clock = c;
    } else if (c.phase() == pf::msg::PHASE_CONTROL) {
      control_by_stamp.emplace(c.stamp_ns(), &c);
    }
    if (c.phase() == pf::msg::PHASE_END && any_by_stamp.count(c.stamp_ns())) continue;
    any_by_stamp.emplace(c.stamp_ns(), &c);
    if (c.phase() != pf::msg::PHASE_END)
      last_control_stamp = std::max(last_control_stamp.value_or(0), c.stamp_ns());
  }
  SensorAnswers answers(clocks, acks);
  const bool answered = answers.complete();
  if (!answered && !clocks.empty())
    spdlog::warn(
        "{}: not every lockstep sensor's {} samples are recorded: each step's inputs are taken from the "
        "clocks, which miss the frame steps a volunteer (a simulated mocap) acked unasked",
        file.string(), pf::dds::kLockstepAck);
  for (const auto& imu : rec.imus) {
    if (rec.end_clock && imu.stamp_ns >= rec.end_clock->stamp_ns()) continue;
    if (!rec.end_clock && last_control_stamp && imu.stamp_ns > *last_control_stamp) continue;
    if (!rec.steps.empty() && imu.stamp_ns <= rec.steps.back().stamp_ns) continue;
    Step step{rec.steps.size(), imu.stamp_ns, {}, {}};
    if (auto it = control_by_stamp.find(imu.stamp_ns); it != control_by_stamp.end()) {
      step.step = it->second->step();
      step.count_from(*it->second);
    } else if (auto next = any_by_stamp.upper_bound(imu.stamp_ns); next != any_by_stamp.end()) {
      if (auto same = any_by_stamp.find(imu.stamp_ns); same != any_by_stamp.end())
        step.step = same->second->step();
      step.count_from(*next->second);
    }
    // A volunteer's frame step has no clock: the recorded acks, where the recording has every
    // sensor's, give each step's counts exactly.
    if (answered) answers.count(imu.seq, imu.stamp_ns, step);
    rec.steps.push_back(step);
  }
  return rec;
}

class CommandInbox {
 public:
  void push(const pf::msg::ActuatorCommand& c) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      inbox_.push_back(c);
    }
    cv_.notify_all();
  }
  // The first command answering `stamp_ns` within `timeout`; older answers are dropped.
  std::optional<pf::msg::ActuatorCommand> wait_for(std::uint64_t stamp_ns,
                                                   std::chrono::milliseconds timeout) {
    pf::dds::StopSignal::WakeGuard wake([this] {
      std::lock_guard<std::mutex> lock(mutex_);
      cv_.notify_all();
    });
    std::unique_lock<std::mutex> lock(mutex_);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!pf::dds::StopSignal::requested()) {
      while (!inbox_.empty()) {
        auto c = inbox_.front();
        inbox_.pop_front();
        if (c.state_stamp_ns() == stamp_ns) return c;
      }
      if (cv_.wait_until(lock, deadline) == std::cv_status::timeout && inbox_.empty()) return std::nullopt;
    }
    return std::nullopt;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<pf::msg::ActuatorCommand> inbox_;
};

}  // namespace

std::uint64_t play_lockstep_controller(const PlayOptions& options) {
  if (options.commands_out.empty())
    throw std::runtime_error("--lockstep-controller needs --commands-out FILE");
  const Recording rec = load(options.file);
  std::ofstream out(options.commands_out, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot open " + options.commands_out.string() + " for writing");

  CommandInbox inbox;
  pf::dds::Participant participant(options.domain, "pf-bag-play");
  auto clock_writer = participant.make_writer<pf::msg::LockstepClockPubSubType>(pf::dds::kLockstepClock);
  auto command_reader = participant.make_reader<pf::msg::ActuatorCommandPubSubType>(
      pf::dds::kCommand, [&inbox](const pf::msg::ActuatorCommand& c) { inbox.push(c); });
  pf::dds::RawPublisher publisher(participant);
  auto& imu_writer = publisher.add_writer(pf::dds::kImu, rec.imu_type);
  pf::dds::RawWriter* pose_writer =
      rec.poses.empty() ? nullptr : &publisher.add_writer(pf::dds::kMocapPose, rec.pose_type);
  pf::dds::RawWriter* setpoint_writer =
      rec.setpoints.empty() ? nullptr : &publisher.add_writer(pf::dds::kSetpoint, rec.setpoint_type);

  const auto match_deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(options.match_timeout_s);
  auto all_matched = [&] {
    return command_reader.matched() > 0 && clock_writer.matched() > 0 && imu_writer.matched() > 0 &&
           (!pose_writer || pose_writer->matched() > 0) &&
           (!setpoint_writer || setpoint_writer->matched() > 0);
  };
  while (!all_matched()) {
    if (pf::dds::StopSignal::wait_for(std::chrono::milliseconds(20))) return 0;
    if (std::chrono::steady_clock::now() > match_deadline) {
      throw std::runtime_error("no controller matched on domain " + std::to_string(options.domain) +
                               " within " + std::to_string(options.match_timeout_s) +
                               " s (needs readers of imu/pose/setpoint/clock and a command writer)");
    }
  }

  pf::logger::TypedCodec<pf::msg::ActuatorCommandPubSubType> codec(pf::dds::kCommand);
  std::string text;
  for (const auto& column : codec.csv_columns()) text += (text.empty() ? "" : ",") + column;
  text += '\n';

  std::size_t poses_sent = 0, setpoints_sent = 0, imu_next = 0, imus_sent = 0;
  std::uint64_t answered = 0;
  const auto step_timeout = std::chrono::duration<double>(options.step_timeout_s);
  const std::uint32_t vehicle = options.vehicle.value_or(1);
  auto send = [&](pf::dds::RawWriter& writer, const RecordedSample& sample) {
    if (!writer.write(sample.bytes.data(), sample.bytes.size())) {
      throw std::runtime_error("DDS refused a sample on " + writer.topic());
    }
  };
  for (const Step& step : rec.steps) {
    if (pf::dds::StopSignal::requested()) break;
    auto inputs_due = [&](const std::vector<RecordedSample>& samples, std::size_t sent,
                          const std::optional<std::uint64_t>& count) {
      if (sent >= samples.size()) return false;
      return count ? sent < *count : samples[sent].stamp_ns <= step.stamp_ns;
    };
    while (setpoint_writer && inputs_due(rec.setpoints, setpoints_sent, step.setpoint_count))
      send(*setpoint_writer, rec.setpoints[setpoints_sent++]);
    while (pose_writer && inputs_due(rec.poses, poses_sent, step.pose_count))
      send(*pose_writer, rec.poses[poses_sent++]);
    while (imu_next < rec.imus.size() && rec.imus[imu_next].stamp_ns < step.stamp_ns) ++imu_next;
    if (imu_next == rec.imus.size() || rec.imus[imu_next].stamp_ns != step.stamp_ns) {
      throw std::runtime_error(options.file.string() + ": no " + std::string(pf::dds::kImu) +
                               " sample stamped " + std::to_string(step.stamp_ns) + " ns for step " +
                               std::to_string(step.step));
    }
    send(imu_writer, rec.imus[imu_next++]);
    ++imus_sent;

    pf::msg::LockstepClock clock;
    clock.vehicle_id(vehicle);
    clock.step(step.step);
    clock.stamp_ns(step.stamp_ns);
    clock.phase(pf::msg::PHASE_CONTROL);
    // This player stands for every recorded sensor: one per topic it replays.
    pf::service::set_sensor_counts(clock, {{"mocap", pf::dds::kMocapPose, poses_sent},
                                           {"setpoint", pf::dds::kSetpoint, setpoints_sent}});
    clock.imu_count(imus_sent);  // the controller waits for exactly this many IMU samples
    clock_writer.write(clock);
    const auto give_up = std::chrono::steady_clock::now() + step_timeout;
    std::optional<pf::msg::ActuatorCommand> command;
    while (!(command = inbox.wait_for(step.stamp_ns, std::chrono::milliseconds(500)))) {
      if (pf::dds::StopSignal::requested()) return answered;
      if (std::chrono::steady_clock::now() > give_up) {
        throw std::runtime_error("no command from the controller for step " + std::to_string(step.step) +
                                 " (stamp " + std::to_string(step.stamp_ns) + " ns) within " +
                                 std::to_string(options.step_timeout_s) + " s");
      }
      clock_writer.write(clock);  // the controller answers a repeated clock again
    }
    codec.append_csv_row(&*command, text);
    text += '\n';
    ++answered;
    if (!options.quiet && answered % 500 == 0) {
      std::fprintf(stderr, "\r[play] lockstep step %llu / %zu", static_cast<unsigned long long>(answered),
                   rec.steps.size());
    }
  }
  if (!options.quiet)
    std::fprintf(stderr, "\r[play] lockstep step %llu / %zu\n", static_cast<unsigned long long>(answered),
                 rec.steps.size());
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + options.commands_out.string());

  pf::msg::LockstepClock end;
  if (rec.end_clock) {
    end = *rec.end_clock;
  } else {
    end.vehicle_id(vehicle);
    end.step(rec.steps.back().step + 1);
    end.stamp_ns(rec.steps.back().stamp_ns);
  }
  end.phase(pf::msg::PHASE_END);
  clock_writer.write(end);
  // The controller exits on PHASE_END; its leaving is the confirmation that it got the sample.
  const auto end_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (command_reader.matched() > 0 && std::chrono::steady_clock::now() < end_deadline) {
    if (pf::dds::StopSignal::wait_for(std::chrono::milliseconds(20))) break;
  }
  return answered;
}

}  // namespace pf::bag
