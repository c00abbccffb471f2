#include <algorithm>
#include <map>

#include "mcap/data_walker.hpp"
#include "mcap/file_io.hpp"
#include "mcap/reader.hpp"

namespace pf::mcap {

using namespace detail;

namespace {

class CountingVisitor : public DataVisitor {
 public:
  CountingVisitor(RecoveryReport& report, DataVisitor* next) : report_(report), next_(next) {}
  void on_header(const Header& h) override { if (next_) next_->on_header(h); }
  void on_schema(const Schema& s) override {
    ++report_.schemas_salvaged;
    if (next_) next_->on_schema(s);
  }
  void on_channel(const Channel& c) override {
    ++report_.channels_salvaged;
    if (next_) next_->on_channel(c);
  }
  void on_chunk(const ChunkIndex& c) override {
    ++report_.chunks_salvaged;
    if (next_) next_->on_chunk(c);
  }
  void on_message(const MessageView& m) override {
    ++report_.messages_salvaged;
    if (next_) next_->on_message(m);
  }
  void on_metadata(const Metadata& m, const MetadataIndex& index) override {
    ++report_.metadata_salvaged;
    if (next_) next_->on_metadata(m, index);
  }

 private:
  RecoveryReport& report_;
  DataVisitor* next_;
};

RecoveryReport salvage_walk(const std::filesystem::path& path, DataVisitor& visitor) {
  RandomAccessFile file(path);
  RecoveryReport report;
  report.file_size = file.size();
  if (file.size() < kMagic.size()) throw FormatError(0, "file of " + std::to_string(file.size()) + " bytes is too small for the MCAP magic");
  const Bytes lead = file.read(0, kMagic.size(), "leading magic");
  if (!std::equal(lead.begin(), lead.end(), kMagic.begin())) throw FormatError(0, "bad leading magic: not an MCAP v0 file");

  CountingVisitor counting(report, &visitor);
  WalkProgress progress;
  try {
    walk_data_section(file, file.size(), counting, progress, /*skip_unknown_records=*/false);
    report.stop_offset = progress.record_offset;
    report.reached_data_end = progress.data_end_found;
    report.stop_reason = progress.data_end_found ? "data end record reached" : "end of file reached";
  } catch (const FormatError& e) {
    report.stop_offset = progress.record_offset;
    report.stop_reason = e.what();
  }
  return report;
}

class ForwardMessages : public DataVisitor {
 public:
  ForwardMessages(const MessageCallback& cb, const MetadataCallback& on_metadata)
      : cb_(cb), on_metadata_(on_metadata) {}
  void on_message(const MessageView& m) override { cb_(m); }
  void on_metadata(const Metadata& m, const MetadataIndex&) override {
    if (on_metadata_) on_metadata_(m);
  }

 private:
  const MessageCallback& cb_;
  const MetadataCallback& on_metadata_;
};

// Re-creates schemas and channels in a new Writer, which assigns its own ids.
class Rewriter : public DataVisitor {
 public:
  Rewriter(const std::filesystem::path& out, WriterOptions options) : out_(out), options_(std::move(options)) {}
  void on_header(const Header& h) override {
    options_.profile = h.profile;
    writer_.open(out_, options_);
  }
  void on_schema(const Schema& s) override { schema_ids_[s.id] = writer_.add_schema(s.name, s.encoding, s.data); }
  void on_channel(const Channel& c) override {
    const uint16_t schema = c.schema_id == 0 ? 0 : schema_ids_.at(c.schema_id);
    channel_ids_[c.id] = writer_.add_channel(schema, c.topic, c.message_encoding, c.metadata);
  }
  void on_message(const MessageView& m) override {
    writer_.write(channel_ids_.at(m.channel_id), m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size());
  }
  void on_metadata(const Metadata& m, const MetadataIndex&) override {
    writer_.write_metadata(m.name, m.metadata);
  }
  void finish() {
    if (!writer_.is_open()) writer_.open(out_, options_);  // header itself was unreadable
    writer_.close();
  }

 private:
  std::filesystem::path out_;
  WriterOptions options_;
  Writer writer_;
  std::map<uint16_t, uint16_t> schema_ids_;
  std::map<uint16_t, uint16_t> channel_ids_;
};

}  // namespace

RecoveryReport scan_salvage(const std::filesystem::path& path, const MessageCallback& callback,
                            const MetadataCallback& on_metadata) {
  ForwardMessages forward(callback, on_metadata);
  return salvage_walk(path, forward);
}

RecoveryReport recover(const std::filesystem::path& in, const std::filesystem::path& out, WriterOptions options) {
  if (std::filesystem::exists(out) && std::filesystem::exists(in) && std::filesystem::equivalent(in, out)) {
    throw std::invalid_argument("mcap::recover: input and output are the same file: " + in.string());
  }
  Rewriter rewriter(out, std::move(options));
  RecoveryReport report = salvage_walk(in, rewriter);
  rewriter.finish();
  return report;
}

}  // namespace pf::mcap
