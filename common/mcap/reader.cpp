#include "mcap/reader.hpp"

#include <algorithm>
#include <cstdio>

#include "mcap/data_walker.hpp"
#include "mcap/file_io.hpp"
#include "mcap/records.hpp"

namespace pf::mcap {

using namespace detail;

namespace {

std::string hex32(uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08x", v);
  return text;
}

// Rebuilds summary information from a linear scan (files written without a summary).
class SummaryBuilder : public DataVisitor {
 public:
  SummaryBuilder(Summary& s, std::vector<Metadata>& records) : s_(s), records_(records) {}
  void on_header(const Header& h) override {
    s_.profile = h.profile;
    s_.library = h.library;
  }
  void on_schema(const Schema& schema) override { s_.schemas[schema.id] = schema; }
  void on_channel(const Channel& channel) override { s_.channels[channel.id] = channel; }
  void on_chunk(const ChunkIndex& index) override {
    s_.chunk_indexes.push_back(index);
    after_chunk_ = true;
  }
  void on_message(const MessageView& m) override {
    auto& st = s_.statistics;
    if (st.message_count == 0) st.message_start_time = st.message_end_time = m.log_time;
    st.message_start_time = std::min(st.message_start_time, m.log_time);
    st.message_end_time = std::max(st.message_end_time, m.log_time);
    ++st.message_count;
    ++st.channel_message_counts[m.channel_id];
  }
  void on_message_index(uint16_t channel, uint64_t offset, uint64_t length) override {
    if (!after_chunk_ || s_.chunk_indexes.empty()) return;
    auto& last = s_.chunk_indexes.back();
    last.message_index_offsets[channel] = offset;
    last.message_index_length += length;
  }
  void on_metadata(const Metadata& metadata, const MetadataIndex& index) override {
    s_.metadata_indexes.push_back(index);
    records_.push_back(metadata);
  }

 private:
  Summary& s_;
  std::vector<Metadata>& records_;
  bool after_chunk_ = false;
};

// Only the Metadata records, for a summary that does not index all of them.
class MetadataCollector : public DataVisitor {
 public:
  explicit MetadataCollector(std::vector<Metadata>& records) : records_(records) {}
  void on_metadata(const Metadata& metadata, const MetadataIndex&) override { records_.push_back(metadata); }

 private:
  std::vector<Metadata>& records_;
};

class MessageForwarder : public DataVisitor {
 public:
  explicit MessageForwarder(const MessageCallback& cb) : cb_(cb) {}
  void on_message(const MessageView& m) override { cb_(m); }

 private:
  const MessageCallback& cb_;
};

}  // namespace

Reader::Reader() = default;
Reader::~Reader() = default;

const Summary& Reader::summary() const {
  if (!file_) throw std::logic_error("mcap::Reader::summary called before open");
  return summary_;
}

const std::map<std::string, std::map<std::string, std::string>>& Reader::metadata() const {
  if (!file_) throw std::logic_error("mcap::Reader::metadata called before open");
  return metadata_;
}

const std::vector<Metadata>& Reader::metadata_records() const {
  if (!file_) throw std::logic_error("mcap::Reader::metadata_records called before open");
  return metadata_records_;
}

void Reader::open(const std::filesystem::path& path) {
  file_.reset();
  summary_ = {};
  metadata_records_.clear();
  metadata_.clear();
  auto file = std::make_unique<RandomAccessFile>(path);
  const uint64_t size = file->size();

  const Bytes lead = file->read(0, kMagic.size(), "leading magic");
  if (!std::equal(lead.begin(), lead.end(), kMagic.begin())) throw FormatError(0, "bad leading magic: not an MCAP v0 file");
  const uint64_t minimum = 2 * kMagic.size() + kRecordPrefixSize + kFooterRecordSize;
  if (size < minimum) {
    throw FormatError(size, "file of " + std::to_string(size) + " bytes is too small for header, footer and closing magic (truncated? try scan_salvage)");
  }
  const uint64_t magic_at = size - kMagic.size();
  const Bytes trail = file->read(magic_at, kMagic.size(), "closing magic");
  if (!std::equal(trail.begin(), trail.end(), kMagic.begin())) {
    throw FormatError(magic_at, "closing magic missing or corrupt (file truncated? try scan_salvage)");
  }

  // Header: the first record after the magic.
  const Bytes hp = file->read(kMagic.size(), kRecordPrefixSize, "header prefix");
  ByteReader hpr(hp, kMagic.size(), "header record");
  if (hpr.u8("opcode") != kHeader) throw FormatError(kMagic.size(), "first record is not a header");
  const uint64_t header_length = hpr.u64("length");
  const uint64_t footer_offset = magic_at - kFooterRecordSize;
  if (header_length > footer_offset - kMagic.size() - kRecordPrefixSize) {
    throw FormatError(kMagic.size(), "header record length " + std::to_string(header_length) + " runs past end of file (size " + std::to_string(size) + ")");
  }
  const Bytes hb = file->read(kMagic.size() + kRecordPrefixSize, header_length, "header content");
  ByteReader hr(hb, kMagic.size() + kRecordPrefixSize, "header record");
  const Header header = parse_header(hr);
  const uint64_t header_end = kMagic.size() + kRecordPrefixSize + header_length;

  // Footer: fixed size, right before the closing magic.
  const Bytes fb = file->read(footer_offset, kFooterRecordSize, "footer");
  ByteReader fr(fb, footer_offset, "footer record");
  if (fr.u8("opcode") != kFooter) throw FormatError(footer_offset, "no footer record before the closing magic");
  const uint64_t footer_length = fr.u64("length");
  if (footer_length != kFooterContentSize) {
    throw FormatError(footer_offset + 1, "footer record length " + std::to_string(footer_length) + ", expected " + std::to_string(kFooterContentSize));
  }
  const Footer footer = parse_footer(fr);

  file_ = std::move(file);
  summary_.profile = header.profile;
  summary_.library = header.library;
  try {
    read_summary(footer_offset, header_end, footer.summary_start, footer.summary_offset_start, footer.summary_crc);
    if (summary_.has_summary) {
      read_indexed_metadata();
    } else {
      rebuild_summary();
    }
    for (const auto& record : metadata_records_) {
      auto& merged = metadata_[record.name];
      for (const auto& [key, value] : record.metadata) merged[key] = value;
    }
  } catch (...) {
    file_.reset();
    throw;
  }
}

void Reader::read_summary(uint64_t footer_offset, uint64_t header_end, uint64_t summary_start,
                          uint64_t summary_offset_start, uint32_t summary_crc) {
  const uint64_t field = footer_offset + kRecordPrefixSize;  // offset of summary_start field
  if (summary_start != 0 && (summary_start < header_end || summary_start > footer_offset)) {
    throw FormatError(field, "footer summary_start " + std::to_string(summary_start) + " lies outside [" +
                                 std::to_string(header_end) + ", " + std::to_string(footer_offset) + "]");
  }
  if (summary_offset_start != 0 &&
      (summary_offset_start < std::max(summary_start, header_end) || summary_offset_start > footer_offset)) {
    throw FormatError(field + 8, "footer summary_offset_start " + std::to_string(summary_offset_start) + " lies outside the summary area");
  }
  if (summary_crc != 0) {
    const uint64_t crc_start = summary_start != 0 ? summary_start : footer_offset;
    const uint64_t crc_end = footer_offset + kRecordPrefixSize + 16;
    const Bytes covered = file_->read(crc_start, crc_end - crc_start, "summary");
    const uint32_t actual = crc32_of(covered);
    if (actual != summary_crc) {
      throw FormatError(crc_start, "summary CRC mismatch: footer stores " + hex32(summary_crc) + ", summary hashes to " + hex32(actual));
    }
  }
  data_limit_ = summary_start != 0 ? summary_start : footer_offset;
  if (summary_start == 0) return;

  const uint64_t summary_end = summary_offset_start != 0 ? summary_offset_start : footer_offset;
  const Bytes section = file_->read(summary_start, summary_end - summary_start, "summary section");
  uint64_t pos = 0;
  while (pos < section.size()) {
    const uint64_t at = summary_start + pos;
    if (section.size() - pos < kRecordPrefixSize) throw FormatError(at, "truncated record prefix in summary section");
    ByteReader pr(std::span<const std::byte>(section).subspan(pos, kRecordPrefixSize), at, "summary record");
    const uint8_t opcode = pr.u8("opcode");
    const uint64_t length = pr.u64("length");
    if (length > section.size() - pos - kRecordPrefixSize) {
      throw FormatError(at, std::string(opcode_name(opcode)) + " record length " + std::to_string(length) +
                                " runs past end of summary section (at " + std::to_string(summary_end) + ")");
    }
    ByteReader r(std::span<const std::byte>(section).subspan(pos + kRecordPrefixSize, length), at + kRecordPrefixSize,
                 std::string(opcode_name(opcode)) + " record");
    switch (opcode) {
      case kSchema: {
        Schema s = parse_schema(r);
        summary_.schemas[s.id] = std::move(s);
        break;
      }
      case kChannel: {
        Channel c = parse_channel(r);
        if (c.schema_id != 0 && summary_.schemas.count(c.schema_id) == 0) {
          throw FormatError(at, "channel " + std::to_string(c.id) + " references unknown schema id " + std::to_string(c.schema_id));
        }
        summary_.channels[c.id] = std::move(c);
        break;
      }
      case kStatistics:
        summary_.statistics = parse_statistics(r);
        summary_.has_statistics_record = true;
        break;
      case kChunkIndex: {
        ChunkIndex c = parse_chunk_index(r);
        if (c.chunk_start_offset < header_end || c.chunk_length < kRecordPrefixSize ||
            c.chunk_start_offset > data_limit_ || c.chunk_length > data_limit_ - c.chunk_start_offset) {
          throw FormatError(at, "chunk index points at [" + std::to_string(c.chunk_start_offset) + ", +" +
                                    std::to_string(c.chunk_length) + ") outside the data section");
        }
        const Bytes op = file_->read(c.chunk_start_offset, 1, "chunk opcode");
        if (static_cast<uint8_t>(op[0]) != kChunk) {
          throw FormatError(at, "chunk index points at offset " + std::to_string(c.chunk_start_offset) + ", which is not a chunk record");
        }
        summary_.chunk_indexes.push_back(std::move(c));
        break;
      }
      case kMetadataIndex: {
        MetadataIndex m = parse_metadata_index(r);
        if (m.offset < header_end || m.length < kRecordPrefixSize || m.offset > data_limit_ ||
            m.length > data_limit_ - m.offset) {
          throw FormatError(at, "metadata index \"" + m.name + "\" points at [" + std::to_string(m.offset) +
                                    ", +" + std::to_string(m.length) + ") outside the data section");
        }
        summary_.metadata_indexes.push_back(std::move(m));
        break;
      }
      case kHeader:
      case kFooter:
      case kDataEnd:
      case kMessage:
      case kChunk:
        throw FormatError(at, std::string(opcode_name(opcode)) + " record not allowed in the summary section");
      default: break;
    }
    pos += kRecordPrefixSize + length;
  }

  if (summary_offset_start != 0) {
    const Bytes offsets = file_->read(summary_offset_start, footer_offset - summary_offset_start, "summary offset section");
    pos = 0;
    while (pos < offsets.size()) {
      const uint64_t at = summary_offset_start + pos;
      if (offsets.size() - pos < kRecordPrefixSize) throw FormatError(at, "truncated record prefix in summary offset section");
      ByteReader pr(std::span<const std::byte>(offsets).subspan(pos, kRecordPrefixSize), at, "summary offset record");
      const uint8_t opcode = pr.u8("opcode");
      const uint64_t length = pr.u64("length");
      if (length > offsets.size() - pos - kRecordPrefixSize) {
        throw FormatError(at, "summary offset record length " + std::to_string(length) + " runs past the footer (at " + std::to_string(footer_offset) + ")");
      }
      if (opcode == kSummaryOffset) {
        ByteReader r(std::span<const std::byte>(offsets).subspan(pos + kRecordPrefixSize, length), at + kRecordPrefixSize, "summary offset record");
        const SummaryOffset o = parse_summary_offset(r);
        if (o.group_start < summary_start || o.group_start > summary_end || o.group_length > summary_end - o.group_start) {
          throw FormatError(at, "summary offset group [" + std::to_string(o.group_start) + ", +" + std::to_string(o.group_length) +
                                    ") lies outside the summary section");
        }
      }
      pos += kRecordPrefixSize + length;
    }
  }
  summary_.has_summary = true;
}

void Reader::rebuild_summary() {
  SummaryBuilder builder(summary_, metadata_records_);
  WalkProgress progress;
  walk_data_section(*file_, data_limit_, builder, progress);
  if (!progress.data_end_found) throw FormatError(progress.record_offset, "data section ends without a DataEnd record");
  auto& st = summary_.statistics;
  st.schema_count = static_cast<uint16_t>(summary_.schemas.size());
  st.channel_count = static_cast<uint32_t>(summary_.channels.size());
  st.chunk_count = static_cast<uint32_t>(summary_.chunk_indexes.size());
  st.metadata_count = static_cast<uint32_t>(metadata_records_.size());
}

void Reader::read_indexed_metadata() {
  for (const auto& index : summary_.metadata_indexes) {
    const Bytes record = file_->read(index.offset, index.length, "metadata record");
    ByteReader pr(std::span<const std::byte>(record).first(kRecordPrefixSize), index.offset,
                  "metadata record");
    const uint8_t opcode = pr.u8("opcode");
    if (opcode != kMetadata) {
      throw FormatError(index.offset, "metadata index \"" + index.name + "\" points at a " +
                                          opcode_name(opcode) + " record, not a metadata record");
    }
    const uint64_t length = pr.u64("length");
    if (length != index.length - kRecordPrefixSize) {
      throw FormatError(index.offset, "metadata record length " + std::to_string(length) +
                                          " disagrees with its index (" +
                                          std::to_string(index.length - kRecordPrefixSize) + ")");
    }
    ByteReader r(std::span<const std::byte>(record).subspan(kRecordPrefixSize),
                 index.offset + kRecordPrefixSize, "metadata record");
    Metadata m = parse_metadata(r);
    if (m.name != index.name) {
      throw FormatError(index.offset,
                        "metadata record \"" + m.name + "\" is indexed as \"" + index.name + "\"");
    }
    metadata_records_.push_back(std::move(m));
  }
  // Metadata Index records are optional; a writer that counted more metadata than it indexed
  // leaves the rest to be found in the data section.
  if (summary_.has_statistics_record &&
      summary_.statistics.metadata_count > summary_.metadata_indexes.size()) {
    scan_metadata();
  }
}

void Reader::scan_metadata() {
  metadata_records_.clear();
  MetadataCollector collector(metadata_records_);
  WalkProgress progress;
  walk_data_section(*file_, data_limit_, collector, progress);
  if (!progress.data_end_found) {
    throw FormatError(progress.record_offset, "data section ends without a DataEnd record");
  }
}

void Reader::for_each_message(const MessageCallback& callback) const {
  if (!file_) throw std::logic_error("mcap::Reader::for_each_message called before open");
  MessageForwarder forwarder(callback);
  WalkProgress progress;
  walk_data_section(*file_, data_limit_, forwarder, progress);
  if (!progress.data_end_found) throw FormatError(progress.record_offset, "data section ends without a DataEnd record");
}

}  // namespace pf::mcap
