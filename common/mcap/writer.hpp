#pragma once
// MCAP v0 writer: chunked, indexed, with a summary section so readers can seek.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "mcap/compression.hpp"
#include "mcap/types.hpp"

namespace pf::mcap {

struct WriterOptions {
  std::string profile = "";
  std::string library = "passiflight";
  Compression compression = Compression::Zstd;
  // A chunk is compressed and flushed once its uncompressed records reach this many bytes.
  uint64_t chunk_size = 1 << 20;
};

// All public methods are thread-safe. Each finished chunk is flushed to the OS right away, so a
// killed process leaves every completed chunk readable with scan_salvage().
class Writer {
 public:
  Writer() = default;
  ~Writer();  // closes; errors are swallowed (call close() to see them)
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Throws std::runtime_error if the file cannot be created.
  void open(const std::filesystem::path& path, WriterOptions options = {});
  // Ids start at 1 (0 means "no schema"). Schema and Channel records go to the file immediately.
  uint16_t add_schema(std::string name, std::string encoding, std::string data);
  uint16_t add_channel(uint16_t schema_id, std::string topic, std::string message_encoding,
                       std::map<std::string, std::string> metadata = {});
  // Throws std::invalid_argument for an unknown channel, std::logic_error when not open.
  void write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
             const std::byte* data, size_t size);
  // A Metadata record, written to the data section right away (between chunks: the open chunk
  // stays in memory) and indexed in the summary. Names need not be unique. Throws
  // std::logic_error when not open.
  void write_metadata(std::string name, std::map<std::string, std::string> metadata);
  // Compresses and writes the open chunk now (no-op when it is empty), so every message written
  // so far is readable from the file, e.g. before acknowledging the end of a run.
  void finish_chunk();
  // Writes the last chunk, DataEnd, summary, footer and closing magic. Idempotent.
  void close();
  bool is_open() const;

 private:
  // Kept from chunk to chunk with its capacity: a recorder's chunks then cost no allocation.
  struct OpenChunk {
    std::vector<std::byte> records;
    uint64_t start_time = 0;
    uint64_t end_time = 0;
    uint64_t messages = 0;
    // channel -> (log_time, offset); a channel without messages in this chunk has an empty list
    std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> index;
  };

  void require_open(const char* what) const;
  void emit(const std::vector<std::byte>& bytes, bool data_section = true);
  void flush_chunk();

  mutable std::mutex mutex_;
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  WriterOptions options_;
  uint64_t position_ = 0;
  uint32_t data_crc_ = 0;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  OpenChunk chunk_;
  detail::Compressor compressor_;
  std::vector<std::byte> chunk_record_;  // the Chunk record and its indexes, reused likewise
};

}  // namespace pf::mcap
