#pragma once
// Plain data shared by the MCAP writer, reader and salvage code (MCAP spec, major version 0).
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pf::mcap {

enum class Compression { None, Zstd, Lz4 };

// The spelling MCAP uses in Chunk records: "", "zstd", "lz4".
std::string_view compression_name(Compression compression);
std::optional<Compression> compression_from_name(std::string_view name);

// Malformed input. what() always starts with "offset N: " so the byte position can be found
// with a hex viewer.
class FormatError : public std::runtime_error {
 public:
  FormatError(uint64_t offset, const std::string& problem);
  uint64_t offset() const noexcept { return offset_; }

 private:
  uint64_t offset_;
};

struct Schema {
  uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;
  bool operator==(const Schema&) const = default;
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;  // 0 means "no schema"
  std::string topic;
  std::string message_encoding;
  std::map<std::string, std::string> metadata;
  bool operator==(const Channel&) const = default;
};

struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

struct ChunkIndex {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t chunk_start_offset = 0;  // file offset of the Chunk record's opcode
  uint64_t chunk_length = 0;        // whole record, opcode and length prefix included
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
};

// A Metadata record: named string pairs about the whole file (not tied to a channel or a time).
struct Metadata {
  std::string name;
  std::map<std::string, std::string> metadata;
  bool operator==(const Metadata&) const = default;
};

struct MetadataIndex {
  uint64_t offset = 0;  // file offset of the Metadata record's opcode
  uint64_t length = 0;  // whole record, opcode and length prefix included
  std::string name;
  bool operator==(const MetadataIndex&) const = default;
};

struct Summary {
  std::string profile;
  std::string library;
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  Statistics statistics;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<MetadataIndex> metadata_indexes;  // file order
  // True when the footer pointed at a summary section whose CRC (if set) matched. When false the
  // fields above were rebuilt by scanning the data section.
  bool has_summary = false;
  bool has_statistics_record = false;
};

// Borrowed view of one message; `data` is valid only during the callback that receives it.
struct MessageView {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;
  uint64_t publish_time = 0;
  std::span<const std::byte> data;
};

struct RecoveryReport {
  uint64_t file_size = 0;
  // Where the scan stopped: the first incomplete or invalid record, or the end of the data
  // section / file when everything was readable.
  uint64_t stop_offset = 0;
  std::string stop_reason;
  bool reached_data_end = false;  // a valid DataEnd record was found
  uint64_t chunks_salvaged = 0;
  uint64_t messages_salvaged = 0;
  uint64_t schemas_salvaged = 0;
  uint64_t channels_salvaged = 0;
  uint64_t metadata_salvaged = 0;
};

}  // namespace pf::mcap
