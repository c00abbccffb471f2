#pragma once
// The recording core of pf-logger, usable without main(): subscribes to the passiflight topics,
// feeds every sample to the topic's sinks (CSV files by default), keeps summary.json current and
// answers the lockstep END handshake with a LockstepAck from node "logger".
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "dds/participant.hpp"
#include "lockstep/recording_progress.hpp"
#include "logger/topic_sink.hpp"
#include "logger/wake_batcher.hpp"
#include "passiflight.h"

namespace pf::logger {

inline constexpr const char* kLoggerNodeName = "pf-logger";  // participant and pf/health node
inline constexpr const char* kLoggerAckNode = "logger";      // LockstepAck.node
inline constexpr const char* kSummaryFileName = "summary.json";
// In lockstep the logger also acks "recorded everything through step s" (LockstepAck.step = s)
// every pf::msg::RECORDER_PROGRESS_EVERY steps, so a plant with a recorder window never runs
// further ahead than the DDS histories can hold (see the plant's lockstep.recorder_window_steps).

struct RecorderOptions {
  std::uint32_t domain = 0;
  std::uint32_t vehicle = 1;              // whose samples the END handshake counts
  std::filesystem::path out_dir;          // created if missing
  std::string topic_regex;                // empty: every topic; else ECMAScript, searched in the name
  std::vector<std::string> ready_topics;  // see ready()
  std::chrono::milliseconds end_guard{10'000};
  std::chrono::milliseconds flush_period{1'000};
  std::chrono::milliseconds summary_period{3'000};
  // Extra sinks beside the CSV files (e.g. MCAP), one instance per recorded topic.
  std::vector<SinkFactory> extra_sinks;
  bool write_csv = true;  // false: only extra_sinks (summary.json is still written)
  // Lockstep: reliable, transient-local, deep: nothing is lost. RealtimeRecorder: readers that
  // match the realtime (best-effort) writers; what is lost shows as gaps in summary.json.
  dds::QosSet qos = dds::QosSet::Lockstep;
  // A receive thread that was idle sleeps this long before it takes its next sample, so the
  // samples meanwhile cost their writers no wake-up (wake_batcher.hpp). 0: take each at once.
  std::chrono::microseconds wake_batch{1000};
};

// Topics the pattern selects, in kAllTopics order. Throws std::invalid_argument on a bad pattern
// or one that selects nothing.
std::vector<std::string> select_topics(const std::string& topic_regex);

// "a,b , c" -> {"a","b","c"}; empty items are dropped.
std::vector<std::string> split_topic_list(const std::string& list);

class Recorder {
 public:
  // Creates the output directory and every file, then the DDS participant "pf-logger" and one
  // reader per selected topic. Throws std::runtime_error / std::invalid_argument (one line,
  // naming the path or option) on an unusable directory or file, a bad --topics pattern, or a
  // ready topic that is unknown or not recorded.
  explicit Recorder(RecorderOptions options);
  // finish()es.
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  const std::vector<std::string>& recorded_topics() const { return recorded_topics_; }
  const std::filesystem::path& out_dir() const { return options_.out_dir; }
  // The participant the readers live on (for HealthPublisher etc.); gone after finish().
  dds::Participant& participant() { return *participant_; }

  // True once the reader of every options.ready_topics entry matched at least one writer
  // (immediately when the list is empty).
  bool ready() const;

  // Samples recorded so far on `topic` (all vehicles); 0 for a topic not recorded.
  std::uint64_t count(const std::string& topic) const;
  std::uint64_t total_count() const;
  // Per recorded topic, the samples missing from its writers' sequence numbers so far (what
  // summary.json calls "gaps"); final once finish() returned.
  std::map<std::string, std::uint64_t> gaps() const;

  // Step of the last END handshake answered with an ack, if any.
  std::optional<std::uint64_t> end_acked_step() const;

  // Stops recording: deletes the participant (no callback runs afterwards), flushes and closes
  // every file, rewrites summary.json. Idempotent. Throws on an I/O failure.
  void finish();

 private:
  struct Channel;
  // What a clock's step needs recorded, per channel slot (an index into channels_, of those
  // recorded): what the plant, the controller and the sensors had published by that step's CONTROL
  // phase (or by the END).
  lockstep::StepNeeds needs_of(const pf::msg::LockstepClock& clock) const;
  std::uint64_t recorded_count(std::size_t slot) const;

  template <class PubSubType>
  void subscribe(Channel& channel);
  void on_sample(Channel& channel, const void* message, const eprosima::fastdds::dds::SampleInfo& info);
  void on_clock(const pf::msg::LockstepClock& clock);
  void run_worker();
  void answer_end(const lockstep::StepNeeds& request);
  std::vector<std::string> end_shortfalls(const lockstep::StepNeeds& request) const;
  void queue_progress(const pf::msg::LockstepClock& clock);
  void advance_progress();
  void send_ack(std::uint64_t step, const char* why);
  void flush_all();
  void commit_all();
  void for_each_sink(void (TopicSink::*step)());
  void write_summary() const;
  Channel* channel(const std::string& topic) const;
  std::optional<std::size_t> recorded_slot(const std::string& topic) const;

  RecorderOptions options_;
  std::vector<std::string> recorded_topics_;
  std::vector<SinkFactory> sink_factories_;
  std::chrono::steady_clock::time_point started_;
  std::vector<std::unique_ptr<Channel>> channels_;
  // The plant's channels a lockstep step's completeness is judged by (none when not recorded).
  std::optional<std::size_t> truth_slot_, imu_slot_, command_slot_, vehicle_status_slot_;

  // Guards the handshake state below; also what the worker sleeps on.
  mutable std::mutex progress_mutex_;
  mutable std::condition_variable progress_;
  std::optional<lockstep::StepNeeds> pending_end_;
  std::optional<std::uint64_t> end_in_progress_;
  std::optional<std::uint64_t> end_acked_;
  bool stopping_ = false;
  std::atomic<bool> end_waiting_{false};  // an END handshake is counting samples

  // Lockstep progress: steps seen but not yet fully recorded.
  std::mutex progress_queue_mutex_;
  lockstep::RecordingProgress progress_steps_{pf::msg::RECORDER_PROGRESS_EVERY};
  std::atomic<bool> progress_pending_{false};

  std::mutex finish_mutex_;
  bool finished_ = false;
  std::thread worker_;
  WakeBatcher batcher_{std::chrono::microseconds(0)};
  // Around every DDS callback: the batch sleep of a receive thread that was idle, and its end.
  void pace_begin();
  void pace_end();
  dds::Writer<pf::msg::LockstepAck> ack_writer_;
  // Last member: destroyed first, so no DDS callback can run on a half-destroyed Recorder.
  std::unique_ptr<dds::Participant> participant_;
};

}  // namespace pf::logger
