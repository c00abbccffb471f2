#pragma once
// Sequential walk over the data section, shared by Reader (strict) and salvage (stop at first
// problem). Chunks are validated completely (framing, decompression, CRC, inner records) before
// any of their content reaches the visitor, so a visitor only ever sees whole, valid chunks.
#include <cstdint>

#include "mcap/file_io.hpp"
#include "mcap/records.hpp"

namespace pf::mcap::detail {

class DataVisitor {
 public:
  virtual ~DataVisitor() = default;
  virtual void on_header(const Header&) {}
  // Called once per schema/channel id, on its first appearance (in or out of a chunk).
  virtual void on_schema(const Schema&) {}
  virtual void on_channel(const Channel&) {}
  // `index` is filled except for the message index fields, which follow via on_message_index.
  virtual void on_chunk(const ChunkIndex& /*index*/) {}
  virtual void on_message(const MessageView&) {}
  virtual void on_message_index(uint16_t /*channel*/, uint64_t /*offset*/, uint64_t /*record_length*/) {}
  // `index` locates the record in the file, as a Metadata Index in the summary would.
  virtual void on_metadata(const Metadata& /*metadata*/, const MetadataIndex& /*index*/) {}
};

struct WalkProgress {
  uint64_t record_offset = 0;  // start of the record being processed (or where the walk ended)
  bool data_end_found = false;
};

// Walks from the leading magic until a DataEnd record (whose CRC is checked against all bytes
// before it) or until `limit`. Throws FormatError at the first problem; `progress` then tells
// which record failed.
// `skip_unknown_records`: the spec lets readers skip opcodes they do not know, which is right
// when the data section CRC backs the walk up; salvage turns it off, because there an unknown
// opcode most likely is a damaged known one and skipping it would silently drop a chunk.
void walk_data_section(const RandomAccessFile& file, uint64_t limit, DataVisitor& visitor, WalkProgress& progress,
                       bool skip_unknown_records = true);

}  // namespace pf::mcap::detail
