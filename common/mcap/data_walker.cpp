#include "mcap/data_walker.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

#include "mcap/compression.hpp"

namespace pf::mcap::detail {
namespace {

std::string hex32(uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08x", v);
  return text;
}

// Schemas and channels seen so far; redefinitions must be identical (spec requirement).
class Catalog {
 public:
  bool knows_channel(uint16_t id) const { return channels_.count(id) != 0; }
  bool knows_schema(uint16_t id) const { return schemas_.count(id) != 0; }

  // Returns true if the schema is new.
  bool check_schema(const Schema& s, uint64_t offset) const {
    auto it = schemas_.find(s.id);
    if (it == schemas_.end()) return true;
    if (!(it->second == s)) throw FormatError(offset, "schema id " + std::to_string(s.id) + " redefined with different content");
    return false;
  }
  bool check_channel(const Channel& c, uint64_t offset, const Catalog* pending) const {
    if (c.schema_id != 0 && !knows_schema(c.schema_id) && !(pending && pending->knows_schema(c.schema_id))) {
      throw FormatError(offset, "channel " + std::to_string(c.id) + " references unknown schema id " + std::to_string(c.schema_id));
    }
    auto it = channels_.find(c.id);
    if (it == channels_.end()) return true;
    if (!(it->second == c)) throw FormatError(offset, "channel id " + std::to_string(c.id) + " redefined with different content");
    return false;
  }
  void add(const Schema& s) { schemas_.emplace(s.id, s); }
  void add(const Channel& c) { channels_.emplace(c.id, c); }

 private:
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
};

class Walker {
 public:
  Walker(const RandomAccessFile& file, uint64_t limit, DataVisitor& visitor, WalkProgress& progress, bool skip_unknown)
      : file_(file), limit_(limit), visitor_(visitor), progress_(progress), skip_unknown_(skip_unknown) {}

  void run() {
    progress_ = {};
    Bytes magic = file_.read(0, kMagic.size(), "leading magic");
    if (!std::equal(magic.begin(), magic.end(), kMagic.begin())) throw FormatError(0, "bad leading magic: not an MCAP v0 file");
    crc_ = crc32_update(0, magic);
    uint64_t offset = kMagic.size();
    bool first = true;
    while (offset < limit_) {
      progress_.record_offset = offset;
      offset = record(offset, first);
      first = false;
      if (progress_.data_end_found) return;
    }
    progress_.record_offset = offset;
    if (first) throw FormatError(offset, "file ends before the header record");
  }

 private:
  std::string limit_text() const {
    return limit_ == file_.size() ? "end of file (size " + std::to_string(limit_) + ")"
                                  : "end of data section (at " + std::to_string(limit_) + ")";
  }

  // Processes one record at `offset`, returns the offset of the next one.
  uint64_t record(uint64_t offset, bool first) {
    if (limit_ - offset < kRecordPrefixSize) {
      throw FormatError(offset, "truncated record prefix: " + std::to_string(limit_ - offset) + " bytes before " + limit_text());
    }
    Bytes prefix = file_.read(offset, kRecordPrefixSize, "record prefix");
    ByteReader pr(prefix, offset, "record prefix");
    const uint8_t opcode = pr.u8("opcode");
    const uint64_t length = pr.u64("length");
    const std::string name = opcode_name(opcode);
    if (length > limit_ - offset - kRecordPrefixSize) {
      throw FormatError(offset, name + " record length " + std::to_string(length) + " runs past " + limit_text());
    }
    if (first && opcode != kHeader) throw FormatError(offset, "first record is " + name + ", expected header");
    if (!first && opcode == kHeader) throw FormatError(offset, "second header record");

    const uint64_t body_offset = offset + kRecordPrefixSize;
    Bytes body = file_.read(body_offset, length, "record content");
    ByteReader r(body, body_offset, name + " record");

    if (opcode == kDataEnd) {
      const uint32_t stored = parse_data_end(r);
      if (stored != 0 && stored != crc_) {
        throw FormatError(offset, "data section CRC mismatch: DataEnd stores " + hex32(stored) + ", data hashes to " + hex32(crc_));
      }
      progress_.data_end_found = true;
      return body_offset + length;
    }
    crc_ = crc32_update(crc_, prefix);
    crc_ = crc32_update(crc_, body);

    switch (opcode) {
      case kHeader: visitor_.on_header(parse_header(r)); break;
      case kSchema: {
        Schema s = parse_schema(r);
        if (catalog_.check_schema(s, offset)) {
          catalog_.add(s);
          visitor_.on_schema(s);
        }
        break;
      }
      case kChannel: {
        Channel c = parse_channel(r);
        if (catalog_.check_channel(c, offset, nullptr)) {
          catalog_.add(c);
          visitor_.on_channel(c);
        }
        break;
      }
      case kMessage: {
        MessageView m = parse_message(r);
        if (!catalog_.knows_channel(m.channel_id)) throw FormatError(offset, "message references unknown channel id " + std::to_string(m.channel_id));
        visitor_.on_message(m);
        break;
      }
      case kChunk: chunk(r, offset, length); break;
      case kMessageIndex:
        if (previous_opcode_ != kChunk && previous_opcode_ != kMessageIndex) {
          throw FormatError(offset, std::string("message index record follows a ") + opcode_name(previous_opcode_) + " record, not a chunk");
        }
        visitor_.on_message_index(parse_message_index_channel(r), offset, kRecordPrefixSize + length);
        break;
      case kMetadata: {
        Metadata m = parse_metadata(r);
        MetadataIndex index{offset, kRecordPrefixSize + length, m.name};
        visitor_.on_metadata(m, index);
        break;
      }
      case kAttachment:
        break;  // a valid data record that carries nothing we read
      case kFooter:
      case kChunkIndex:
      case kAttachmentIndex:
      case kStatistics:
      case kMetadataIndex:
      case kSummaryOffset:
        throw FormatError(offset, name + " record (opcode " + std::to_string(opcode) + ") not allowed in the data section");
      default:
        if (!skip_unknown_) throw FormatError(offset, "unknown record opcode " + std::to_string(opcode));
        break;
    }
    previous_opcode_ = opcode;
    return body_offset + length;
  }

  void chunk(ByteReader& r, uint64_t offset, uint64_t length) {
    const ChunkHeader h = parse_chunk_header(r);
    Bytes records = decompress(h.compression, h.records, h.uncompressed_size, offset);
    if (h.uncompressed_crc != 0) {
      const uint32_t actual = crc32_of(records);
      if (actual != h.uncompressed_crc) {
        throw FormatError(offset, "chunk CRC mismatch: stores " + hex32(h.uncompressed_crc) + ", records hash to " + hex32(actual));
      }
    }

    // Parse everything first; only a fully valid chunk is handed to the visitor.
    Catalog pending;
    std::vector<Schema> new_schemas;
    std::vector<Channel> new_channels;
    std::vector<MessageView> messages;
    uint64_t pos = 0;
    auto where = [&](uint64_t inner) {
      return "chunk at offset " + std::to_string(offset) + ", uncompressed byte " + std::to_string(inner);
    };
    while (pos < records.size()) {
      const uint64_t left = records.size() - pos;
      if (left < kRecordPrefixSize) throw FormatError(offset, where(pos) + ": truncated record prefix");
      ByteReader pr(std::span<const std::byte>(records).subspan(pos, kRecordPrefixSize), pos, where(pos));
      const uint8_t opcode = pr.u8("opcode");
      const uint64_t inner_length = pr.u64("length");
      if (inner_length > left - kRecordPrefixSize) {
        throw FormatError(offset, where(pos) + ": " + opcode_name(opcode) + " record length " +
                                      std::to_string(inner_length) + " runs past end of chunk records (" +
                                      std::to_string(records.size()) + " bytes)");
      }
      auto content = std::span<const std::byte>(records).subspan(pos + kRecordPrefixSize, inner_length);
      try {
        ByteReader ir(content, pos + kRecordPrefixSize, std::string(opcode_name(opcode)) + " record");
        switch (opcode) {
          case kSchema: {
            Schema s = parse_schema(ir);
            if (catalog_.check_schema(s, offset) && pending.check_schema(s, offset)) {
              pending.add(s);
              new_schemas.push_back(std::move(s));
            }
            break;
          }
          case kChannel: {
            Channel c = parse_channel(ir);
            if (catalog_.check_channel(c, offset, &pending) && pending.check_channel(c, offset, &catalog_)) {
              pending.add(c);
              new_channels.push_back(std::move(c));
            }
            break;
          }
          case kMessage: {
            MessageView m = parse_message(ir);
            if (!catalog_.knows_channel(m.channel_id) && !pending.knows_channel(m.channel_id)) {
              throw FormatError(offset, "message references unknown channel id " + std::to_string(m.channel_id));
            }
            messages.push_back(m);
            break;
          }
          default:
            throw FormatError(offset, std::string(opcode_name(opcode)) + " record (opcode " + std::to_string(opcode) + ") not allowed in a chunk");
        }
      } catch (const FormatError& e) {
        // Inner positions are relative to the uncompressed records; re-anchor at the chunk.
        const std::string text = e.what();
        const size_t colon = text.find(": ");
        throw FormatError(offset, where(pos) + ": " + (colon == std::string::npos ? text : text.substr(colon + 2)));
      }
      pos += kRecordPrefixSize + inner_length;
    }

    for (const auto& s : new_schemas) {
      catalog_.add(s);
      visitor_.on_schema(s);
    }
    for (const auto& c : new_channels) {
      catalog_.add(c);
      visitor_.on_channel(c);
    }
    ChunkIndex index;
    index.message_start_time = h.message_start_time;
    index.message_end_time = h.message_end_time;
    index.chunk_start_offset = offset;
    index.chunk_length = kRecordPrefixSize + length;
    index.compression = h.compression;
    index.compressed_size = h.records.size();
    index.uncompressed_size = h.uncompressed_size;
    visitor_.on_chunk(index);
    for (const auto& m : messages) visitor_.on_message(m);
  }

  const RandomAccessFile& file_;
  uint64_t limit_;
  DataVisitor& visitor_;
  WalkProgress& progress_;
  bool skip_unknown_;
  Catalog catalog_;
  uint32_t crc_ = 0;
  uint8_t previous_opcode_ = kHeader;
};

}  // namespace

void walk_data_section(const RandomAccessFile& file, uint64_t limit, DataVisitor& visitor, WalkProgress& progress,
                       bool skip_unknown_records) {
  Walker(file, std::min(limit, file.size()), visitor, progress, skip_unknown_records).run();
}

}  // namespace pf::mcap::detail
