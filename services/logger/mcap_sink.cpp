#include "logger/mcap_sink.hpp"

#include <spdlog/spdlog.h>

#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "dds/participant.hpp"
#include "mcap/omgidl_evolution.hpp"

namespace pf::logger {

std::string passiflight_idl_text() {
  std::ifstream in(PF_IDL_FILE, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in || text.str().empty())
    throw std::runtime_error(std::string("cannot read the IDL contract ") + PF_IDL_FILE);
  return text.str();
}

std::optional<std::vector<std::string>> members_appended_since(const std::string& recorded_idl,
                                                               const std::string& type_name) {
  // Read once per process: a tool asks for each of a recording's channels.
  static const std::string ours = [] {
    try {
      return passiflight_idl_text();
    } catch (const std::exception&) {
      return std::string();
    }
  }();
  if (ours.empty()) return std::vector<std::string>{};
  // A schema without IDL text (some writers leave it empty) tells nothing; one whose text does
  // not define the type is not vouched for.
  if (recorded_idl == ours || recorded_idl.empty()) return std::vector<std::string>{};
  if (!mcap::defines_struct(recorded_idl, type_name)) return std::nullopt;
  return mcap::appended_members(recorded_idl, ours, type_name);
}

std::string recorder_qos_name(dds::QosSet qos) {
  switch (qos) {
    case dds::QosSet::Lockstep:
      return "lockstep";
    case dds::QosSet::RealtimeRecorder:
      return "realtime";
    case dds::QosSet::Realtime:
      return "realtime-vehicle";
  }
  throw std::invalid_argument("recorder_qos_name: unknown QosSet " + std::to_string(static_cast<int>(qos)));
}

McapRecording::McapRecording(const std::filesystem::path& path, mcap::WriterOptions options)
    : path_(path), idl_(passiflight_idl_text()) {
  if (path.has_parent_path()) {
    std::error_code ignored;
    std::filesystem::create_directories(path.parent_path(), ignored);
  }
  writer_.open(path, std::move(options));
  drainer_ = std::thread([this] { drain(); });
}

void McapRecording::drain() {
  std::vector<Pending> batch;
  std::unique_lock<std::mutex> lock(queue_mutex_);
  while (true) {
    // Woken for a full batch, a commit or close; otherwise it looks every kDrainPeriod. Being
    // woken per sample costs a futex call and a context switch each, which at tens of
    // thousands of samples per second is most of the recorder's CPU on a 2-core machine.
    queue_changed_.wait_for(lock, kDrainPeriod,
                            [&] { return stopping_ || drain_requested_ || queue_.size() >= kWakeBatch; });
    if (queue_.empty() && stopping_) return;
    drain_requested_ = false;
    if (queue_.empty()) continue;
    batch.swap(queue_);
    in_flight_ = batch.size();
    lock.unlock();
    std::string failure;
    for (const auto& p : batch) {
      try {
        writer_.write(p.channel, p.sequence, p.log_time_ns, p.publish_time_ns,
                      reinterpret_cast<const std::byte*>(p.cdr.data()), p.cdr.size());
      } catch (const std::exception& e) {
        if (failure.empty()) failure = e.what();
      }
    }
    lock.lock();
    for (auto& p : batch) {
      if (spares_.size() >= kMaxSpares) break;
      spares_.push_back(std::move(p.cdr));
    }
    batch.clear();
    in_flight_ = 0;
    if (error_.empty()) error_ = failure;
    queue_changed_.notify_all();
  }
}

void McapRecording::wait_drained() {
  std::unique_lock<std::mutex> lock(queue_mutex_);
  drain_requested_ = true;
  queue_changed_.notify_all();
  queue_changed_.wait(lock, [&] { return (queue_.empty() && in_flight_ == 0) || !drainer_.joinable(); });
}

void McapRecording::rethrow_error() {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  if (!error_.empty()) throw std::runtime_error(error_);
}

McapRecording::~McapRecording() {
  try {
    close();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
  }
}

std::uint16_t McapRecording::add_channel(const TopicCodec& codec) {
  std::uint16_t schema = 0;
  {
    std::lock_guard<std::mutex> lock(schemas_mutex_);
    const std::string type = codec.type_name();
    auto it = schema_ids_.find(type);
    if (it == schema_ids_.end())
      it = schema_ids_.emplace(type, writer_.add_schema(type, "omgidl", idl_)).first;
    schema = it->second;
  }
  auto metadata = dds::Participant::reader_qos_description(codec.topic());
  return writer_.add_channel(schema, codec.topic(), "cdr", std::move(metadata));
}

void McapRecording::write(std::uint16_t channel, std::uint64_t sequence, std::uint64_t log_time_ns,
                          std::uint64_t publish_time_ns, std::vector<std::uint8_t> cdr) {
  // MCAP sequences are 32 bits; wrapping is allowed by the spec and harmless for readers.
  const auto sequence32 = static_cast<std::uint32_t>(sequence & std::numeric_limits<std::uint32_t>::max());
  bool wake = false;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    if (stopping_) throw std::logic_error(path_.string() + ": sample written after close()");
    queue_.push_back({channel, sequence32, log_time_ns, publish_time_ns, std::move(cdr)});
    wake = queue_.size() == kWakeBatch;
  }
  if (wake) queue_changed_.notify_all();
}

std::vector<std::uint8_t> McapRecording::spare_buffer() {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  if (spares_.empty()) return {};
  std::vector<std::uint8_t> buffer = std::move(spares_.back());
  spares_.pop_back();
  return buffer;
}

void McapRecording::commit() {
  wait_drained();
  rethrow_error();
  if (writer_.is_open()) writer_.finish_chunk();
}

void McapRecording::write_recorder_metadata(const std::map<std::string, std::uint64_t>& gaps,
                                            dds::QosSet qos) {
  std::map<std::string, std::string> gap_text;
  for (const auto& [topic, n] : gaps) gap_text[topic] = std::to_string(n);
  // The Writer puts both between chunks right away; samples still queued follow in later chunks.
  writer_.write_metadata(kGapsMetadataName, std::move(gap_text));
  writer_.write_metadata(kRecorderMetadataName, {{"qos", recorder_qos_name(qos)}});
}

void McapRecording::close() {
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    stopping_ = true;
  }
  queue_changed_.notify_all();
  if (drainer_.joinable()) drainer_.join();  // the drainer empties the queue before it returns
  writer_.close();
  rethrow_error();
}

namespace {

class McapTopicSink final : public TopicSink {
 public:
  McapTopicSink(std::shared_ptr<McapRecording> recording, const TopicCodec& codec)
      : recording_(std::move(recording)), codec_(codec), channel_(recording_->add_channel(codec)) {}

  void write(const RecordedSample& sample) override {
    std::vector<std::uint8_t> cdr = recording_->spare_buffer();
    codec_.serialize_cdr_into(sample.message, cdr);
    recording_->write(channel_, sample.index, sample.receive_ns, sample.source_ns, std::move(cdr));
  }
  // pf_mcap pushes each completed chunk to the OS itself; the open chunk is left to grow.
  void flush() override {}
  void commit() override { recording_->commit(); }

 private:
  std::shared_ptr<McapRecording> recording_;
  const TopicCodec& codec_;
  std::uint16_t channel_;
};

}  // namespace

SinkFactory mcap_sink_factory(std::shared_ptr<McapRecording> recording) {
  return [recording](const TopicCodec& codec) -> std::unique_ptr<TopicSink> {
    return std::make_unique<McapTopicSink>(recording, codec);
  };
}

}  // namespace pf::logger
