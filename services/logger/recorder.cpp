#include "logger/recorder.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <stdexcept>
#include <type_traits>

#include "dds/topics.hpp"
#include "logger/csv_sink.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::logger {

namespace {

std::uint64_t realtime_ns() {
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::uint64_t>(now.tv_sec) * 1'000'000'000ull + static_cast<std::uint64_t>(now.tv_nsec);
}

std::uint64_t source_time_ns(const eprosima::fastdds::dds::SampleInfo& info) {
  const auto& t = info.source_timestamp;
  if (t.seconds() < 0) return 0;
  return static_cast<std::uint64_t>(t.seconds()) * 1'000'000'000ull + t.nanosec();
}

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

std::string known_topics() {
  std::string text;
  for (const char* topic : dds::kAllTopics) text += (text.empty() ? "" : ", ") + std::string(topic);
  return text;
}

// Calls f.template operator()<PubSubType>() with the PubSubType of `topic`.
template <class F>
void with_topic_type(const std::string& topic, F&& f) {
  if (topic == dds::kMocapPose) return f.template operator()<pf::msg::MocapPosePubSubType>();
  if (topic == dds::kImu) return f.template operator()<pf::msg::ImuStatePubSubType>();
  if (topic == dds::kCommand) return f.template operator()<pf::msg::ActuatorCommandPubSubType>();
  if (topic == dds::kControllerStatus) return f.template operator()<pf::msg::ControllerStatusPubSubType>();
  if (topic == dds::kSetpoint) return f.template operator()<pf::msg::SetpointPubSubType>();
  if (topic == dds::kSimTruth) return f.template operator()<pf::msg::SimTruthPubSubType>();
  if (topic == dds::kJoystickRaw) return f.template operator()<pf::msg::JoystickRawPubSubType>();
  if (topic == dds::kHealth) return f.template operator()<pf::msg::NodeHealthPubSubType>();
  if (topic == dds::kLockstepClock) return f.template operator()<pf::msg::LockstepClockPubSubType>();
  if (topic == dds::kLockstepAck) return f.template operator()<pf::msg::LockstepAckPubSubType>();
  if (topic == dds::kVehicleControl) return f.template operator()<pf::msg::VehicleControlPubSubType>();
  if (topic == dds::kVehicleStatus) return f.template operator()<pf::msg::VehicleStatusPubSubType>();
  throw std::logic_error("pf-logger has no message type for topic " + topic);
}

}  // namespace

struct Recorder::Channel {
  std::string topic;
  bool recorded = false;  // false: read only for the END handshake (the clock)
  std::unique_ptr<TopicCodec> codec;
  std::function<int()> matched;

  std::mutex mutex;  // serializes sink calls: DDS callback vs flushes
  std::vector<std::unique_ptr<TopicSink>> sinks;
  bool write_failed = false;  // an I/O error was logged already
  std::map<eprosima::fastrtps::rtps::GUID_t, eprosima::fastrtps::rtps::SequenceNumber_t> last_sequence;

  std::atomic<std::uint64_t> count{0};
  std::atomic<std::uint64_t> gaps{0};           // samples skipped in some writer's sequence numbers
  std::atomic<std::uint64_t> vehicle_count{0};  // samples of options.vehicle
};

std::vector<std::string> select_topics(const std::string& topic_regex) {
  std::vector<std::string> selected;
  if (topic_regex.empty()) {
    for (const char* topic : dds::kAllTopics) selected.emplace_back(topic);
    return selected;
  }
  std::regex pattern;
  try {
    pattern = std::regex(topic_regex, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    throw std::invalid_argument("--topics: invalid regular expression '" + topic_regex + "': " + e.what());
  }
  for (const char* topic : dds::kAllTopics) {
    if (std::regex_search(topic, pattern)) selected.emplace_back(topic);
  }
  if (selected.empty()) {
    throw std::invalid_argument("--topics '" + topic_regex + "' matches no topic (topics: " + known_topics() +
                                ")");
  }
  return selected;
}

std::vector<std::string> split_topic_list(const std::string& list) {
  std::vector<std::string> items;
  std::size_t begin = 0;
  while (begin <= list.size()) {
    std::size_t end = list.find(',', begin);
    if (end == std::string::npos) end = list.size();
    std::string item = list.substr(begin, end - begin);
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    if (first != std::string::npos) items.push_back(item.substr(first, last - first + 1));
    begin = end + 1;
  }
  return items;
}

Recorder::Recorder(RecorderOptions options)
    : options_(std::move(options)),
      started_(std::chrono::steady_clock::now()),
      batcher_(options_.wake_batch) {
  recorded_topics_ = select_topics(options_.topic_regex);
  for (const auto& topic : options_.ready_topics) {
    const bool known = std::any_of(std::begin(dds::kAllTopics), std::end(dds::kAllTopics),
                                   [&](const char* t) { return topic == t; });
    if (!known) {
      throw std::invalid_argument("--ready-topics: unknown topic '" + topic + "' (topics: " + known_topics() +
                                  ")");
    }
    if (!contains(recorded_topics_, topic) && topic != dds::kLockstepClock) {
      throw std::invalid_argument("--ready-topics: topic " + topic + " is not recorded (--topics '" +
                                  options_.topic_regex + "')");
    }
  }

  std::error_code error;
  std::filesystem::create_directories(options_.out_dir, error);
  if (error || !std::filesystem::is_directory(options_.out_dir)) {
    throw std::runtime_error("cannot create output directory " + options_.out_dir.string() + ": " +
                             (error ? error.message() : std::string("not a directory")));
  }
  if (options_.write_csv) sink_factories_.push_back(csv_sink_factory(options_.out_dir));
  for (auto& factory : options_.extra_sinks) sink_factories_.push_back(factory);

  // Files first, so an unwritable directory fails before any DDS entity exists.
  for (const char* topic : dds::kAllTopics) {
    const bool recorded = contains(recorded_topics_, topic);
    if (!recorded && topic != std::string(dds::kLockstepClock)) continue;
    with_topic_type(topic, [&]<class PubSubType>() {
      auto channel = std::make_unique<Channel>();
      channel->topic = topic;
      channel->recorded = recorded;
      channel->codec = std::make_unique<TypedCodec<PubSubType>>(topic);
      if (recorded) {
        for (auto& factory : sink_factories_) channel->sinks.push_back(factory(*channel->codec));
      }
      channels_.push_back(std::move(channel));
    });
  }
  write_summary();
  truth_slot_ = recorded_slot(dds::kSimTruth);
  imu_slot_ = recorded_slot(dds::kImu);
  command_slot_ = recorded_slot(dds::kCommand);
  vehicle_status_slot_ = recorded_slot(dds::kVehicleStatus);

  participant_ = std::make_unique<dds::Participant>(options_.domain, kLoggerNodeName,
                                                    dds::participant_profile_for(options_.qos));
  ack_writer_ = participant_->make_writer<pf::msg::LockstepAckPubSubType>(dds::kLockstepAck);
  for (auto& channel : channels_) {
    with_topic_type(channel->topic, [&]<class PubSubType>() { subscribe<PubSubType>(*channel); });
  }
  worker_ = std::thread([this] { run_worker(); });
}

template <class PubSubType>
void Recorder::subscribe(Channel& channel) {
  using Message = typename PubSubType::type;
  Channel* target = &channel;
  using Info = eprosima::fastdds::dds::SampleInfo;
  std::function<void(const Message&, const Info&)> callback;
  if constexpr (std::is_same_v<Message, pf::msg::LockstepClock>) {
    callback = [this, target](const Message& m, const Info& info) {
      pace_begin();
      on_sample(*target, &m, info);
      on_clock(m);
      pace_end();
    };
  } else {
    callback = [this, target](const Message& m, const Info& info) {
      pace_begin();
      on_sample(*target, &m, info);
      pace_end();
    };
  }
  auto reader =
      participant_->make_reader_with_info<PubSubType>(channel.topic, std::move(callback), options_.qos);
  channel.matched = [reader] { return reader.matched(); };
}

namespace {
// Per receive thread: Fast DDS runs one per transport, each with its own queue.
thread_local WakeBatcher::ThreadState batch_thread;
}  // namespace

void Recorder::pace_begin() {
  const auto nap = batcher_.sleep_before(batch_thread, WakeBatcher::Clock::now());
  if (nap <= WakeBatcher::Clock::duration::zero()) return;
  std::this_thread::sleep_for(nap);
  batch_thread.last_sleep_end = WakeBatcher::Clock::now();
}

void Recorder::pace_end() { batch_thread.last_end = WakeBatcher::Clock::now(); }

Recorder::~Recorder() {
  try {
    finish();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
  }
}

void Recorder::on_sample(Channel& channel, const void* message,
                         const eprosima::fastdds::dds::SampleInfo& info) {
  if (!channel.recorded) return;
  const std::uint64_t received = realtime_ns();
  {
    std::lock_guard<std::mutex> lock(channel.mutex);
    // Fast DDS hands the logger's own samples (health, ack) to its readers twice (intra-process
    // and through the transport); a writer's sequence numbers only grow, so a repeat is a copy.
    const auto& identity = info.sample_identity;
    auto [last, first_from_writer] =
        channel.last_sequence.try_emplace(identity.writer_guid(), identity.sequence_number());
    if (!first_from_writer) {
      if (identity.sequence_number() <= last->second) return;
      const auto skipped = (identity.sequence_number() - last->second).to64long() - 1;
      if (skipped > 0) channel.gaps.fetch_add(static_cast<std::uint64_t>(skipped));
      last->second = identity.sequence_number();
    }
    const RecordedSample sample{message, received, channel.count.load(), source_time_ns(info)};
    for (auto& sink : channel.sinks) {
      try {
        sink->write(sample);
      } catch (const std::exception& e) {
        if (!channel.write_failed) spdlog::error("{}", e.what());
        channel.write_failed = true;
      }
    }
    channel.count.fetch_add(1);
    if (channel.codec->vehicle_id(message) == options_.vehicle) channel.vehicle_count.fetch_add(1);
  }
  if (progress_pending_.load()) advance_progress();
  // Only an END handshake waits on counts; checked after the increment so the waiter, which
  // raises the flag before testing the counts, cannot miss this sample.
  if (end_waiting_.load()) {
    { std::lock_guard<std::mutex> lock(progress_mutex_); }
    progress_.notify_all();
  }
}

void Recorder::queue_progress(const pf::msg::LockstepClock& clock) {
  {
    std::lock_guard<std::mutex> lock(progress_queue_mutex_);
    progress_steps_.queue(needs_of(clock));
    progress_pending_.store(true);
  }
  advance_progress();
}

void Recorder::advance_progress() {
  std::optional<std::uint64_t> ack_step;
  {
    std::lock_guard<std::mutex> lock(progress_queue_mutex_);
    ack_step = progress_steps_.advance([this](std::size_t slot) { return recorded_count(slot); });
    progress_pending_.store(progress_steps_.pending());
  }
  if (ack_step) send_ack(*ack_step, "recorded through");
}

void Recorder::on_clock(const pf::msg::LockstepClock& clock) {
  if (clock.vehicle_id() != options_.vehicle) return;
  // A sensing step's clock counts what the sensors had published before it: a step behind at
  // worst, which only makes the progress acks conservative.
  if (clock.phase() == pf::msg::PHASE_CONTROL || clock.phase() == pf::msg::PHASE_SENSE ||
      clock.phase() == pf::msg::PHASE_PROGRESS) {
    queue_progress(clock);
    return;
  }
  if (clock.phase() != pf::msg::PHASE_END) return;
  {
    std::lock_guard<std::mutex> lock(progress_mutex_);
    // The plant re-sends END until it sees an ack: answer each step once.
    if (end_acked_ == clock.step() || end_in_progress_ == clock.step() ||
        (pending_end_ && pending_end_->step == clock.step())) {
      return;
    }
    pending_end_ = needs_of(clock);
  }
  progress_.notify_all();
}

void Recorder::run_worker() {
  using Clock = std::chrono::steady_clock;
  auto next_flush = Clock::now() + options_.flush_period;
  auto next_summary = Clock::now() + options_.summary_period;
  bool io_error_logged = false;
  std::unique_lock<std::mutex> lock(progress_mutex_);
  while (!stopping_) {
    if (pending_end_) {
      const lockstep::StepNeeds request = *pending_end_;
      pending_end_.reset();
      end_in_progress_ = request.step;
      lock.unlock();
      answer_end(request);
      lock.lock();
      continue;
    }
    progress_.wait_until(lock, std::min(next_flush, next_summary),
                         [&] { return stopping_ || pending_end_.has_value(); });
    if (stopping_ || pending_end_) continue;
    const auto now = Clock::now();
    const bool flush_due = now >= next_flush;
    const bool summary_due = now >= next_summary;
    if (!flush_due && !summary_due) continue;
    lock.unlock();
    try {
      flush_all();
      if (summary_due) write_summary();
    } catch (const std::exception& e) {
      if (!io_error_logged) spdlog::error("{}", e.what());
      io_error_logged = true;
    }
    lock.lock();
    next_flush = now + options_.flush_period;
    if (summary_due) next_summary = now + options_.summary_period;
  }
}

// IMU samples and commands are counted by the plant rather than derived from the step, because a
// fault (a stopped IMU, a silent controller) leaves steps without them.
lockstep::StepNeeds Recorder::needs_of(const pf::msg::LockstepClock& clock) const {
  lockstep::StepNeeds n;
  n.step = clock.step();
  const auto need = [&n](std::optional<std::size_t> slot, std::uint64_t want) {
    if (slot) n.need(*slot, want);
  };
  need(truth_slot_, clock.step() + 1);
  need(imu_slot_, clock.imu_count());
  need(command_slot_, clock.command_count());
  need(vehicle_status_slot_, clock.status_count());
  const std::size_t sensors = std::min(clock.sensor_topics().size(), clock.published().size());
  for (std::size_t i = 0; i < sensors; ++i) {
    const auto& topic = clock.sensor_topics()[i];
    if (topic.size() == 0) continue;  // not heard from yet: nothing to wait for
    need(recorded_slot(topic.to_string()), clock.published()[i]);
  }
  return n;
}

std::uint64_t Recorder::recorded_count(std::size_t slot) const {
  return channels_[slot]->vehicle_count.load();
}

std::vector<std::string> Recorder::end_shortfalls(const lockstep::StepNeeds& request) const {
  std::vector<std::string> missing;
  for (std::size_t i = 0; i < request.count; ++i) {
    const auto [slot, want] = request.needs[i];
    const std::uint64_t have = recorded_count(slot);
    if (have < want)
      missing.push_back(channels_[slot]->topic + " " + std::to_string(have) + "/" + std::to_string(want));
  }
  return missing;
}

void Recorder::answer_end(const lockstep::StepNeeds& request) {
  {
    std::unique_lock<std::mutex> lock(progress_mutex_);
    end_waiting_.store(true);
    const bool complete = progress_.wait_for(lock, options_.end_guard,
                                             [&] { return stopping_ || end_shortfalls(request).empty(); });
    end_waiting_.store(false);
    if (stopping_) {
      end_in_progress_.reset();
      return;
    }
    if (!complete) {
      std::string missing;
      for (const auto& m : end_shortfalls(request)) missing += (missing.empty() ? "" : ", ") + m;
      spdlog::warn(
          "lockstep END step {}: after {} ms still short of {} (have/want, vehicle {}); "
          "acknowledging anyway",
          request.step, options_.end_guard.count(), missing, options_.vehicle);
    }
  }
  try {
    flush_all();
    commit_all();
    write_summary();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
  }
  send_ack(request.step, "END");
  spdlog::info("lockstep END step {}: {} samples recorded and flushed, acknowledged", request.step,
               total_count());
  {
    std::lock_guard<std::mutex> lock(progress_mutex_);
    end_in_progress_.reset();
    end_acked_ = request.step;
  }
  progress_.notify_all();
}

void Recorder::send_ack(std::uint64_t step, const char* why) {
  pf::msg::LockstepAck ack;
  ack.vehicle_id(options_.vehicle);
  ack.node(kLoggerAckNode);
  ack.step(step);
  ack.published_count(total_count());
  if (!ack_writer_.write(ack)) spdlog::warn("lockstep {} step {}: DDS refused the ack", why, step);
}

void Recorder::flush_all() { for_each_sink(&TopicSink::flush); }

void Recorder::commit_all() { for_each_sink(&TopicSink::commit); }

// Every sink gets its turn even when an earlier one fails: one full disk must not keep the
// other files from reaching it too. The first failure is what gets reported.
void Recorder::for_each_sink(void (TopicSink::*step)()) {
  std::string first_error;
  for (auto& c : channels_) {
    std::lock_guard<std::mutex> lock(c->mutex);
    for (auto& sink : c->sinks) {
      try {
        ((*sink).*step)();
      } catch (const std::exception& e) {
        if (first_error.empty()) first_error = e.what();
      }
    }
  }
  if (!first_error.empty()) throw std::runtime_error(first_error);
}

void Recorder::write_summary() const {
  nlohmann::json topics = nlohmann::json::object();
  for (const auto& c : channels_) {
    if (!c->recorded) continue;
    topics[c->topic] = {
        {"count", c->count.load()}, {"gaps", c->gaps.load()}, {"file", csv_file_name(c->topic)}};
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  const nlohmann::json summary = {{"topics", topics}, {"duration_wall_s", wall_s}};

  // Written beside and renamed over, so a reader never sees half a file.
  const auto path = options_.out_dir / kSummaryFileName;
  const auto temporary = options_.out_dir / (std::string(kSummaryFileName) + ".tmp");
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << summary.dump(2) << '\n';
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + temporary.string() + ": " + std::strerror(errno));
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) throw std::runtime_error("cannot write " + path.string() + ": " + error.message());
}

std::optional<std::size_t> Recorder::recorded_slot(const std::string& topic) const {
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i]->topic == topic && channels_[i]->recorded) return i;
  }
  return std::nullopt;
}

Recorder::Channel* Recorder::channel(const std::string& topic) const {
  for (const auto& c : channels_) {
    if (c->topic == topic) return c.get();
  }
  return nullptr;
}

bool Recorder::ready() const {
  for (const auto& topic : options_.ready_topics) {
    const Channel* c = channel(topic);
    if (c == nullptr || !c->matched || c->matched() < 1) return false;
  }
  return true;
}

std::uint64_t Recorder::count(const std::string& topic) const {
  const Channel* c = channel(topic);
  return c == nullptr ? 0 : c->count.load();
}

std::map<std::string, std::uint64_t> Recorder::gaps() const {
  std::map<std::string, std::uint64_t> gaps;
  for (const auto& c : channels_) {
    if (c->recorded) gaps[c->topic] = c->gaps.load();
  }
  return gaps;
}

std::uint64_t Recorder::total_count() const {
  std::uint64_t total = 0;
  for (const auto& c : channels_) total += c->count.load();
  return total;
}

std::optional<std::uint64_t> Recorder::end_acked_step() const {
  std::lock_guard<std::mutex> lock(progress_mutex_);
  return end_acked_;
}

void Recorder::finish() {
  std::lock_guard<std::mutex> guard(finish_mutex_);
  if (finished_) return;
  finished_ = true;
  {
    std::lock_guard<std::mutex> lock(progress_mutex_);
    stopping_ = true;
  }
  progress_.notify_all();
  if (worker_.joinable()) worker_.join();
  participant_.reset();  // no callback runs after this
  std::string first_error;
  try {
    flush_all();
  } catch (const std::exception& e) {
    first_error = e.what();
  }
  for (auto& c : channels_) {
    std::lock_guard<std::mutex> lock(c->mutex);
    c->sinks.clear();  // closes the files
  }
  write_summary();
  if (!first_error.empty()) throw std::runtime_error(first_error);
}

}  // namespace pf::logger
