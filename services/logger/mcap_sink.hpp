#pragma once
// The MCAP output of pf-logger: one file shared by every topic (pf_mcap's Writer locks itself),
// one schema per DDS type carrying the IDL text, one "cdr" channel per topic whose metadata holds
// the topic's reader QoS, log time = receive time, publish time = DDS source timestamp.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "dds/participant.hpp"
#include "logger/topic_sink.hpp"
#include "mcap/writer.hpp"

namespace pf::logger {

// Metadata records pf-logger writes when it stops cleanly (a killed logger's file has neither):
//   passiflight.gaps      recorded topic -> samples missing from its writers' sequence numbers,
//                         decimal text (summary.json's "gaps")
//   passiflight.recorder  "qos" -> the recorder's QoS family, see recorder_qos_name()
inline constexpr const char* kGapsMetadataName = "passiflight.gaps";
inline constexpr const char* kRecorderMetadataName = "passiflight.recorder";
// "lockstep" (Lockstep), "realtime" (RealtimeRecorder), "realtime-vehicle" (Realtime, the
// vehicle's keep-last-1 readers, which pf-logger does not use).
std::string recorder_qos_name(dds::QosSet qos);

// The whole text of idl/passiflight.idl (path baked in at build time). Throws naming the path.
std::string passiflight_idl_text();

// The members this build's `type_name` has gained at its end since a recording made with
// `recorded_idl` (its schema's data), by mcap::appended_members: empty for the same type, and
// where nothing is known (an empty schema, or this build's IDL cannot be read), so the bytes are
// decoded as they are; nullopt when the type differs otherwise (or the recorded IDL does not
// define it): the recorded bytes cannot be trusted to mean here what they meant then.
std::optional<std::vector<std::string>> members_appended_since(const std::string& recorded_idl,
                                                               const std::string& type_name);

// Samples are queued and written (chunks compressed) by a thread of its own, so a DDS listener
// never waits for zstd: a stalled listener makes writers with a bounded history drop samples.
class McapRecording {
 public:
  // Creates (truncates) the file. Throws std::runtime_error naming the path.
  McapRecording(const std::filesystem::path& path, mcap::WriterOptions options);
  ~McapRecording();  // close()s, logging a failure
  McapRecording(const McapRecording&) = delete;
  McapRecording& operator=(const McapRecording&) = delete;

  // Schema of the codec's type (added once per type) and a new channel for its topic.
  std::uint16_t add_channel(const TopicCodec& codec);
  void write(std::uint16_t channel, std::uint64_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, std::vector<std::uint8_t> cdr);
  // A buffer for the next write's CDR bytes: one the drainer is done with, whose capacity is
  // kept, so that a sample costs the receive thread no allocation (and the drainer no free).
  std::vector<std::uint8_t> spare_buffer();
  // Waits until every queued sample is in the file, then completes the open chunk: every
  // sample written so far becomes readable. Throws the first write error, if any.
  void commit();
  // The run's totals as the passiflight.gaps and passiflight.recorder metadata records, for a
  // clean stop: call it after the recorder finished, before close(). Throws after close().
  void write_recorder_metadata(const std::map<std::string, std::uint64_t>& gaps, dds::QosSet qos);
  // Drains the queue, writes summary and footer; idempotent.
  void close();
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Pending {
    std::uint16_t channel;
    std::uint32_t sequence;
    std::uint64_t log_time_ns;
    std::uint64_t publish_time_ns;
    std::vector<std::uint8_t> cdr;
  };
  void drain();
  void wait_drained();
  void rethrow_error();

  std::filesystem::path path_;
  std::string idl_;
  mcap::Writer writer_;

  std::mutex queue_mutex_;
  std::condition_variable queue_changed_;
  std::vector<Pending> queue_;  // swapped with the drainer's batch: both keep their capacity
  std::vector<std::vector<std::uint8_t>> spares_;
  static constexpr std::size_t kMaxSpares = 4096;
  static constexpr std::size_t kWakeBatch = 1024;
  static constexpr std::chrono::milliseconds kDrainPeriod{5};
  std::size_t in_flight_ = 0;     // taken from the queue, not yet in the writer
  bool drain_requested_ = false;  // commit() waits for an empty queue
  bool stopping_ = false;
  std::string error_;  // first write failure
  std::thread drainer_;
  std::mutex schemas_mutex_;
  std::map<std::string, std::uint16_t> schema_ids_;  // DDS type name -> schema id
};

SinkFactory mcap_sink_factory(std::shared_ptr<McapRecording> recording);

}  // namespace pf::logger
